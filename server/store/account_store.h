// The account tables of the task database (schema version 2): each user's password and PIN
// hashes (argon2id strings, next to the name, email and role TaskStore keeps), the sessions
// that tokens stand for (only a hash of a token's secret half is stored), the failed-attempt
// counters that throttle sign-ins and PINs, and the append-only audit log.
//
// A view on an open TaskStore: the same file, the same lock, and TaskStore::transaction()
// covers these tables too. Nothing here hashes or checks a secret (server/accounts does);
// SQLite failures throw StoreError as in TaskStore.
#pragma once

#include "common/accounts.h"
#include "server/store/task_store.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cobot::store {

struct Account {
  User user;
  std::string password_hash;  // empty: cannot sign in
  std::string pin_hash;       // empty: no PIN set
  bool operator==(const Account&) const = default;
};

struct Session {
  std::string selector;     // the token's public half, unique
  std::string secret_hash;  // raw bytes of the hash of its secret half
  std::string user;
  TimeMs created = 0;
  TimeMs expires = 0;
  std::optional<TimeMs> revoked;
  std::string identity;
  bool operator==(const Session&) const = default;
};

// Failed attempts in a row under a key ("login:alice"), and when the last one was.
struct Attempts {
  int failures = 0;
  TimeMs last_failure = 0;
  bool operator==(const Attempts&) const = default;
};

class AccountStore {
 public:
  // `store` must outlive this view.
  explicit AccountStore(TaskStore& store);

  TaskStore& tasks() { return store_; }

  std::optional<Account> find(std::string_view name) const;  // any case, as TaskStore::findUser
  // Both false when there is no such user.
  bool setPasswordHash(std::string_view name, std::string_view hash);
  bool setPinHash(std::string_view name, std::string_view hash);
  // Removes the user and every session of theirs; false when there was none.
  bool remove(std::string_view name);
  std::size_t administratorCount() const;

  void addSession(const Session& session);
  std::optional<Session> session(std::string_view selector) const;
  // Both return how many sessions they revoked (already revoked or expired ones are left).
  std::size_t revoke(std::string_view selector, TimeMs now);
  std::size_t revokeAll(std::string_view user, TimeMs now, std::string_view except_selector = {});

  Attempts attempts(std::string_view key) const;
  void setAttempts(std::string_view key, const Attempts& attempts);
  void clearAttempts(std::string_view key);

  // Appends (entry.seq and a zero time are ignored: the time is entry.time); returns the seq.
  std::int64_t appendAudit(const AuditEntry& entry);
  // Entries with time >= since, oldest first, at most `limit`.
  std::vector<AuditEntry> auditSince(TimeMs since, std::size_t limit) const;
  // Times of the entries of `kind` with time >= since, newest first, at most `limit`.
  std::vector<TimeMs> auditTimes(std::string_view kind, TimeMs since, std::size_t limit) const;

 private:
  TaskStore& store_;
};

}  // namespace cobot::store
