#include "server/accounts/account_service.h"

#include "common/log.h"
#include "common/text.h"
#include "server/accounts/secrets.h"

#include <algorithm>
#include <stdexcept>

namespace cobot::accounts {
namespace {

constexpr std::size_t kRecentLogins = 32;

std::string loginKey(std::string_view name) { return "login:" + asciiLower(name); }
std::string pinKey(std::string_view name) { return "pin:" + asciiLower(name); }

std::string seconds(TimeMs ms) { return std::to_string((ms + kSecondMs - 1) / kSecondMs) + " s"; }

template <typename Reply, typename Request>
Reply replyTo(const Request& request, ReplyStatus status, std::string reason = {}, std::string field = {}) {
  Reply r;
  r.client_id = request.client_id;
  r.request_id = request.request_id;
  r.status = status;
  r.reason = std::move(reason);
  if constexpr (requires { r.field; }) r.field = std::move(field);
  return r;
}

bool plausibleEmail(std::string_view email) {
  const auto at = email.find('@');
  return at != std::string_view::npos && at > 0 && at + 1 < email.size() && email.find(' ') == std::string_view::npos;
}

}  // namespace

std::string_view toString(DialogCancelPolicy policy) {
  switch (policy) {
    case DialogCancelPolicy::Name: return "name";
    case DialogCancelPolicy::Pin: return "pin";
    case DialogCancelPolicy::Off: return "off";
  }
  return "?";
}

std::optional<DialogCancelPolicy> parseDialogCancelPolicy(std::string_view text) {
  const std::string t = asciiLower(text);
  if (t == "name") return DialogCancelPolicy::Name;
  if (t == "pin") return DialogCancelPolicy::Pin;
  if (t == "off") return DialogCancelPolicy::Off;
  return std::nullopt;
}

void AccountOptions::validate() const {
  if (token_lifetime <= 0) throw std::invalid_argument("token_lifetime must be positive");
  if (free_failures < 0) throw std::invalid_argument("free_failures must not be negative");
  if (backoff_initial <= 0 || backoff_max < backoff_initial)
    throw std::invalid_argument("backoff_initial must be positive and at most backoff_max");
  if (global_failures < 1 || global_window <= 0)
    throw std::invalid_argument("global_failures and global_window must be positive");
}

AccountService::AccountService(store::AccountStore& store, AccountOptions options) : store_(store), options_(options) {
  options_.validate();
}

void AccountService::record(AuditEntry entry, TimeMs now) {
  entry.time = now;
  store_.appendAudit(entry);
}

void AccountService::recordForgery(const std::string& identity, const std::string& what, const std::string& detail,
                                   TimeMs now) {
  log::warn("refused a forged {} from {}: {}", what, identity, detail);
  record({.kind = "forgery", .who = "", .identity = identity, .robot = "", .detail = what + ": " + detail}, now);
}

std::pair<TimeMs, std::string> AccountService::throttled(const std::string& key, const std::string& name,
                                                         TimeMs now) const {
  const auto recent = store_.auditTimes("login-failed", now - options_.global_window + 1,
                                        static_cast<std::size_t>(options_.global_failures));
  if (recent.size() >= static_cast<std::size_t>(options_.global_failures)) {
    const TimeMs wait = recent.back() + options_.global_window - now;
    return {wait, "too many failed sign-ins on this server (" + std::to_string(options_.global_failures) + " within " +
                      seconds(options_.global_window) + "): every sign-in waits; try again in " + seconds(wait)};
  }
  const store::Attempts a = store_.attempts(key);
  if (a.failures < options_.free_failures) return {0, ""};
  const int doublings = std::min(a.failures - options_.free_failures, 40);
  const TimeMs backoff = std::min(options_.backoff_max, options_.backoff_initial << doublings);
  const TimeMs wait = a.last_failure + backoff - now;
  if (wait <= 0) return {0, ""};
  return {wait, "too many failed tries for '" + name + "' (" + std::to_string(a.failures) + " in a row; after " +
                    std::to_string(options_.free_failures) + " each try waits twice as long as the one before, from " +
                    seconds(options_.backoff_initial) + " up to " + seconds(options_.backoff_max) + "): try again in " +
                    seconds(wait)};
}

void AccountService::failed(const std::string& key, TimeMs now) {
  store::Attempts a = store_.attempts(key);
  ++a.failures;
  a.last_failure = now;
  store_.setAttempts(key, a);
}

SessionReply AccountService::session(const SessionRequest& request, TimeMs now) {
  if (!request.via_robot.empty()) {
    record({.kind = "refused",
            .who = "",
            .identity = request.identity,
            .robot = request.via_robot,
            .detail = "sign-in or sign-out through a robot"},
           now);
    return replyTo<SessionReply>(request, ReplyStatus::Unauthorized, "a robot's dialog cannot sign in or out");
  }
  return request.op == SessionOp::Login ? login(request, now) : logout(request, now);
}

SessionReply AccountService::login(const SessionRequest& request, TimeMs now) {
  const std::string key = request.client_id + "\n" + request.request_id;
  for (const auto& [k, reply] : recent_logins_)
    if (k == key) return reply;
  if (auto e = checkUserName("user", request.user))
    return replyTo<SessionReply>(request, ReplyStatus::Invalid, e->message(), e->field);
  if (request.password.empty() || request.password.size() > kMaxPassword)
    return replyTo<SessionReply>(request, ReplyStatus::Invalid,
                                 "password: " + std::string(request.password.empty() ? "missing" : "too long") +
                                     " (1 to " + std::to_string(kMaxPassword) + " bytes)",
                                 "password");
  const auto remember = [&](SessionReply reply) {
    recent_logins_.emplace_back(key, reply);
    if (recent_logins_.size() > kRecentLogins) recent_logins_.pop_front();
    return reply;
  };
  const std::string user_key = loginKey(request.user);
  if (auto [wait, why] = throttled(user_key, request.user, now); wait > 0) {
    record({.kind = "login-throttled", .who = request.user, .identity = request.identity, .robot = "", .detail = why},
           now);
    return remember(replyTo<SessionReply>(request, ReplyStatus::Unauthorized, why));
  }
  const auto account = store_.find(request.user);
  const bool ok = account && !account->password_hash.empty()
                      ? accounts::verifySecret(account->password_hash, request.password)
                      : (accounts::spendVerifyTime(request.password), false);
  if (!ok) {
    failed(user_key, now);
    const int failures = store_.attempts(user_key).failures;
    record({.kind = "login-failed",
            .who = request.user,
            .identity = request.identity,
            .robot = "",
            .detail = account ? "wrong password" : "no such account, or it has no password"},
           now);
    log::warn("failed sign-in as '{}' from {} ({} in a row)", request.user, request.identity, failures);
    std::string reason = "wrong user name or password";
    if (failures >= options_.free_failures)
      reason += " (" + std::to_string(failures) + " failures in a row: further tries wait)";
    return remember(replyTo<SessionReply>(request, ReplyStatus::Unauthorized, reason));
  }
  store_.clearAttempts(user_key);
  const auto token = accounts::newToken();
  store_.addSession({token.selector, token.secret_hash, account->user.name, now, now + options_.token_lifetime,
                     std::nullopt, request.identity});
  record({.kind = "login",
          .who = account->user.name,
          .identity = request.identity,
          .robot = "",
          .detail = "token " + token.selector + " until " + formatIso8601(now + options_.token_lifetime)},
         now);
  SessionReply reply = replyTo<SessionReply>(request, ReplyStatus::Success);
  reply.token = token.token;
  reply.user = account->user.name;
  reply.administrator = account->user.role == store::UserRole::Administrator;
  reply.expires = now + options_.token_lifetime;
  return remember(reply);
}

SessionReply AccountService::logout(const SessionRequest& request, TimeMs now) {
  const auto who = authenticate(request.token, now);
  if (const auto* refusal = std::get_if<Refusal>(&who))
    return replyTo<SessionReply>(request, refusal->status, refusal->reason, refusal->field);
  const Caller& caller = std::get<Caller>(who);
  store_.revoke(caller.selector, now);
  record({.kind = "logout",
          .who = caller.name,
          .identity = request.identity,
          .robot = "",
          .detail = "token " + caller.selector + " revoked"},
         now);
  SessionReply reply = replyTo<SessionReply>(request, ReplyStatus::Success);
  reply.user = caller.name;
  return reply;
}

std::variant<Caller, Refusal> AccountService::authenticate(std::string_view token, TimeMs now) const {
  if (token.empty())
    return Refusal{ReplyStatus::Unauthorized, "sign in first: this request needs a token (cobotctl login)", "token"};
  if (auto e = checkTokenForm("token", token)) return Refusal{ReplyStatus::Invalid, e->message(), e->field};
  const auto parts = accounts::splitToken(token);
  const auto session = store_.session(parts->selector);
  // One answer for an unknown selector and a wrong secret: neither says which selectors exist.
  if (!session || !accounts::sameHash(accounts::secretHash(parts->secret), session->secret_hash))
    return Refusal{ReplyStatus::Unauthorized, "unknown token: sign in again (cobotctl login)", "token"};
  if (session->revoked)
    return Refusal{ReplyStatus::Unauthorized,
                   "the token was revoked at " + formatIso8601(*session->revoked) +
                       " (signed out, or the password changed): sign in again",
                   "token"};
  if (session->expires <= now)
    return Refusal{ReplyStatus::Unauthorized,
                   "the token expired at " + formatIso8601(session->expires) + ": sign in again", "token"};
  const auto account = store_.find(session->user);
  if (!account)
    return Refusal{ReplyStatus::Unauthorized, "the account '" + session->user + "' no longer exists", "token"};
  return Caller{account->user.name, account->user.role == store::UserRole::Administrator, session->selector, "", ""};
}

UserReply AccountService::manageUser(const UserRequest& request, TimeMs now) {
  const std::string what =
      "users " + std::string(toString(request.op)) + (request.name.empty() ? "" : " '" + request.name + "'");
  const auto refuse = [&](const Refusal& r, const std::string& who) {
    if (r.status == ReplyStatus::Unauthorized)
      record({.kind = "refused",
              .who = who,
              .identity = request.identity,
              .robot = request.via_robot,
              .detail = what + ": " + r.reason},
             now);
    return replyTo<UserReply>(request, r.status, r.reason, r.field);
  };
  if (!request.via_robot.empty())
    return refuse({ReplyStatus::Unauthorized, "a robot's dialog cannot manage users", ""}, "");
  const auto who = authenticate(request.token, now);
  if (const auto* refusal = std::get_if<Refusal>(&who)) return refuse(*refusal, "");
  const Caller& caller = std::get<Caller>(who);
  if (auto refusal = changeUser(request, caller, now)) return refuse(*refusal, caller.name);
  record({.kind = "user-" + std::string(toString(request.op)),
          .who = caller.name,
          .identity = request.identity,
          .robot = "",
          .detail = what + (request.op == UserOp::Add || request.op == UserOp::Role
                                ? std::string(request.administrator ? " administrator" : " user")
                                : std::string())},
         now);
  log::info("{} by {}", what, caller.name);
  return replyTo<UserReply>(request, ReplyStatus::Success);
}

std::optional<Refusal> AccountService::changeUser(const UserRequest& request, const Caller& caller, TimeMs now) {
  const bool own = request.op == UserOp::Password || request.op == UserOp::Pin;
  const std::string name = own && request.name.empty() ? caller.name : request.name;
  if (auto e = checkUserName("name", name)) return Refusal{ReplyStatus::Invalid, e->message(), e->field};
  const bool self = asciiLower(name) == asciiLower(caller.name);
  if (!caller.administrator && !(own && self))
    return Refusal{ReplyStatus::Unauthorized,
                   own ? "only an administrator may change another user's " +
                             std::string(request.op == UserOp::Pin ? "PIN" : "password")
                       : "only an administrator may " + std::string(toString(request.op)) +
                             " users; you are signed in as '" + caller.name + "', a user",
                   ""};
  const auto account = store_.find(name);
  if (request.op == UserOp::Add) {
    if (account) return Refusal{ReplyStatus::Invalid, "user '" + account->user.name + "' exists already", "name"};
    if (auto e = checkText("email", request.email, 128)) return Refusal{ReplyStatus::Invalid, e->message(), e->field};
    if (!plausibleEmail(request.email))
      return Refusal{ReplyStatus::Invalid, "email: not an email address: '" + request.email + "'", "email"};
    if (auto e = checkPassword("secret", request.secret))
      return Refusal{ReplyStatus::Invalid, "password " + e->reason, "secret"};
    const std::string hash = accounts::hashSecret(request.secret);
    store_.tasks().transaction([&] {
      store_.tasks().upsertUser(
          {name, request.email, request.administrator ? store::UserRole::Administrator : store::UserRole::User});
      store_.setPasswordHash(name, hash);
    });
    return std::nullopt;
  }
  if (!account) return Refusal{ReplyStatus::NotFound, "no user '" + name + "'", "name"};
  const bool last_admin = account->user.role == store::UserRole::Administrator && store_.administratorCount() <= 1;
  switch (request.op) {
    case UserOp::Add: break;
    case UserOp::Remove:
      if (last_admin)
        return Refusal{ReplyStatus::Invalid, "'" + account->user.name + "' is the last administrator", "name"};
      store_.remove(account->user.name);
      break;
    case UserOp::Role: {
      if (last_admin && !request.administrator)
        return Refusal{ReplyStatus::Invalid, "'" + account->user.name + "' is the last administrator", "name"};
      store::User user = account->user;
      user.role = request.administrator ? store::UserRole::Administrator : store::UserRole::User;
      store_.tasks().upsertUser(user);
      break;
    }
    case UserOp::Password: {
      if (auto e = checkPassword("secret", request.secret))
        return Refusal{ReplyStatus::Invalid, "password " + e->reason, "secret"};
      const std::string hash = accounts::hashSecret(request.secret);
      store_.tasks().transaction([&] {
        store_.setPasswordHash(account->user.name, hash);
        // Everyone signed in as that user signs in again, but the one who changed it.
        store_.revokeAll(account->user.name, now, self ? caller.selector : "");
        store_.clearAttempts(loginKey(account->user.name));
      });
      break;
    }
    case UserOp::Pin: {
      if (!request.secret.empty())
        if (auto e = checkPin("secret", request.secret))
          return Refusal{ReplyStatus::Invalid, "PIN: " + e->reason, "secret"};
      const std::string hash = request.secret.empty() ? std::string() : accounts::hashSecret(request.secret);
      store_.tasks().transaction([&] {
        store_.setPinHash(account->user.name, hash);
        store_.clearAttempts(pinKey(account->user.name));
      });
      break;
    }
  }
  return std::nullopt;
}

AuditReply AccountService::audit(const AuditRequest& request, TimeMs now) {
  const auto refuse = [&](const Refusal& r, const std::string& who) {
    if (r.status == ReplyStatus::Unauthorized)
      record({.kind = "refused",
              .who = who,
              .identity = request.identity,
              .robot = request.via_robot,
              .detail = "audit: " + r.reason},
             now);
    return replyTo<AuditReply>(request, r.status, r.reason);
  };
  if (!request.via_robot.empty())
    return refuse({ReplyStatus::Unauthorized, "a robot's dialog cannot read the audit log", ""}, "");
  const auto who = authenticate(request.token, now);
  if (const auto* refusal = std::get_if<Refusal>(&who)) return refuse(*refusal, "");
  const Caller& caller = std::get<Caller>(who);
  if (!caller.administrator)
    return refuse({ReplyStatus::Unauthorized, "only an administrator may read the audit log", ""}, caller.name);
  AuditReply reply = replyTo<AuditReply>(request, ReplyStatus::Success);
  reply.entries = store_.auditSince(request.since, kMaxAuditEntries + 1);
  reply.more = reply.entries.size() > kMaxAuditEntries;
  if (reply.more) reply.entries.resize(kMaxAuditEntries);
  return reply;
}

server::CancelVerdict AccountService::mayCancel(const Caller& caller, const CancelRequest& request, const Task& task,
                                                TimeMs now) {
  if (!caller.via_robot.empty()) return dialogCancel(caller, request, task, now);
  const bool owner = asciiLower(caller.name) == asciiLower(task.owner_name);
  if (owner || caller.administrator) return {true, caller.name + (owner ? "" : " (administrator)"), "", ""};
  return {false, caller.name,
          "only the task's owner (" + task.owner_name + ") or an administrator may cancel task " +
              std::to_string(task.id) + "; you are signed in as '" + caller.name + "'",
          ""};
}

server::CancelVerdict AccountService::dialogCancel(const Caller& caller, const CancelRequest& request, const Task& task,
                                                   TimeMs now) {
  const std::string said = request.requester.empty() ? "someone who gave no name" : "'" + request.requester + "'";
  const std::string by = said + " at " + caller.via_robot + "'s dialog";
  switch (options_.dialog_cancel) {
    case DialogCancelPolicy::Off:
      return {false, by, "cancel by dialog is off on this server: the owner cancels with cobotctl", ""};
    case DialogCancelPolicy::Name: {
      if (request.requester.empty()) return {false, by, "a cancel must say who asks", "requester"};
      const auto account = store_.find(request.requester);
      const bool owner = asciiLower(request.requester) == asciiLower(task.owner_name);
      const bool admin = account && account->user.role == store::UserRole::Administrator;
      if (owner || admin) return {true, by + (owner ? "" : " (administrator)"), "", ""};
      return {false, by,
              "only the task's owner (" + task.owner_name + ") or an administrator may cancel task " +
                  std::to_string(task.id),
              ""};
    }
    case DialogCancelPolicy::Pin: {
      if (request.pin.empty()) return {false, by, "a PIN is needed to cancel by dialog", "pin"};
      // The owner's PIN, or the PIN of the administrator the passer-by named.
      std::vector<store::Account> candidates;
      if (auto owner = store_.find(task.owner_name)) candidates.push_back(*owner);
      if (auto named = store_.find(request.requester); named && named->user.role == store::UserRole::Administrator &&
                                                       asciiLower(named->user.name) != asciiLower(task.owner_name))
        candidates.push_back(*named);
      bool any_pin = false;
      for (const store::Account& a : candidates) {
        if (a.pin_hash.empty()) continue;
        any_pin = true;
        const std::string key = pinKey(a.user.name);
        if (auto [wait, why] = throttled(key, a.user.name, now); wait > 0) return {false, by, why, ""};
        if (accounts::verifySecret(a.pin_hash, request.pin)) {
          store_.clearAttempts(key);
          const bool owner = asciiLower(a.user.name) == asciiLower(task.owner_name);
          return {true,
                  a.user.name + (owner ? "" : " (administrator)") + " with a PIN at " + caller.via_robot + "'s dialog",
                  "", ""};
        }
        failed(key, now);
      }
      if (!any_pin)
        return {false, by,
                "the owner (" + task.owner_name + ") has set no PIN for cancels by dialog (cobotctl users pin)", ""};
      return {false, by, "wrong PIN", ""};
    }
  }
  return {false, by, "unknown dialog policy", ""};
}

}  // namespace cobot::accounts
