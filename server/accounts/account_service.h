// The server's accounts core: signing in (argon2id passwords, throttled failures) and out
// (revocable, expiring tokens), checking a request's token, managing users (administrators;
// everyone their own password and PIN), deciding who may cancel a task -- the signed-in owner or
// an administrator, or for a robot's dialog the server's dialog policy (the paper's name check,
// the owner's spoken PIN, or off) -- and the audit log: every cancel, refusal, sign-in, user
// change and refused forgery, with who, what, when and from which identity.
//
// Pure: no middleware, no clock (every call takes `now`, the fleet's time); one thread at a time
// (the DDS adapter's worker). Expected outcomes are replies; store::StoreError passes through.
#pragma once

#include "common/accounts.h"
#include "server/booking/authorization.h"
#include "server/store/account_store.h"

#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace cobot::accounts {

// What a passer-by must give a robot's dialog to cancel its current task.
enum class DialogCancelPolicy {
  Name,  // the paper's check: the owner's name, or an administrator's
  Pin,   // the PIN the owner (or an administrator) set in their account (`cobotctl users pin`)
  Off,   // cancel by dialog is refused; owners cancel with cobotctl
};
std::string_view toString(DialogCancelPolicy policy);  // "name", "pin", "off"
std::optional<DialogCancelPolicy> parseDialogCancelPolicy(std::string_view text);

struct AccountOptions {
  TimeMs token_lifetime = 12 * kHourMs;
  DialogCancelPolicy dialog_cancel = DialogCancelPolicy::Name;
  // Failed sign-ins (and PINs) of one account in a row: the first `free_failures` cost nothing;
  // after that each try must wait backoff_initial * 2^(failures - free_failures) after the
  // last failure, at most backoff_max. A success (or a new password / PIN) starts over.
  int free_failures = 3;
  TimeMs backoff_initial = 2 * kSecondMs;
  TimeMs backoff_max = 15 * kMinuteMs;
  // The whole server: once `global_failures` sign-ins failed within `global_window`, every
  // sign-in waits until the oldest of them is that old.
  int global_failures = 20;
  TimeMs global_window = kMinuteMs;
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

// Who a request is from, once it was checked.
struct Caller {
  std::string name;  // the account's name as stored; via a robot, the name the passer-by gave
  bool administrator = false;
  std::string selector;  // the token's public half (empty via a robot)
  std::string identity;
  std::string via_robot;
};

struct Refusal {
  ReplyStatus status = ReplyStatus::Unauthorized;
  std::string reason;
  std::string field;
};

class AccountService {
 public:
  // `store` must outlive the service. Throws std::invalid_argument for bad options.
  AccountService(store::AccountStore& store, AccountOptions options = {});

  const AccountOptions& options() const { return options_; }
  std::optional<store::Account> find(std::string_view name) const { return store_.find(name); }

  SessionReply session(const SessionRequest& request, TimeMs now);
  UserReply manageUser(const UserRequest& request, TimeMs now);
  AuditReply audit(const AuditRequest& request, TimeMs now);

  // The signed-in user behind `token`: its form, a session with that secret, not revoked, not
  // expired, an account that still exists. `identity` and `via_robot` are copied into the caller.
  std::variant<Caller, Refusal> authenticate(std::string_view token, TimeMs now) const;

  // Whether `caller` may cancel `task`: a signed-in owner or administrator; via a robot, as
  // the dialog policy says (`request` has the name and PIN the passer-by gave).
  server::CancelVerdict mayCancel(const Caller& caller, const CancelRequest& request, const Task& task, TimeMs now);

  // Appends to the audit log (entry.time is set to `now`).
  void record(AuditEntry entry, TimeMs now);
  // For the checks of what robots and the server publish: a sample that claims to be from
  // someone it is not from (a status, event or schedule), refused. `what` names the sample.
  void recordForgery(const std::string& identity, const std::string& what, const std::string& detail, TimeMs now);

 private:
  // The wait before `key` may try again (0: now), and a sentence saying why.
  std::pair<TimeMs, std::string> throttled(const std::string& key, const std::string& name, TimeMs now) const;
  void failed(const std::string& key, TimeMs now);
  SessionReply login(const SessionRequest& request, TimeMs now);
  SessionReply logout(const SessionRequest& request, TimeMs now);
  std::optional<Refusal> changeUser(const UserRequest& request, const Caller& caller, TimeMs now);
  server::CancelVerdict dialogCancel(const Caller& caller, const CancelRequest& request, const Task& task, TimeMs now);

  store::AccountStore& store_;
  AccountOptions options_;
  // Login replies by client and request id, for a client's resend of the same request (the
  // first reply may be lost in discovery): a resend is answered again, not counted again.
  std::deque<std::pair<std::string, SessionReply>> recent_logins_;
};

}  // namespace cobot::accounts
