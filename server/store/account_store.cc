#include "server/store/account_store.h"

#include "server/store/sqlite_db.h"

namespace cobot::store {

AccountStore::AccountStore(TaskStore& store) : store_(store) {}

std::optional<Account> AccountStore::find(std::string_view name) const {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement s(db, "SELECT name, email, role, password_hash, pin_hash FROM users WHERE name = ?");
  s.bind(name);
  if (!s.step()) return std::nullopt;
  const auto role = parseUserRole(s.text(2));
  if (!role) throw StoreError(db.path.string() + ": user '" + s.text(0) + "': unknown role");
  return Account{{s.text(0), s.text(1), *role}, s.text(3), s.text(4)};
}

bool AccountStore::setPasswordHash(std::string_view name, std::string_view hash) {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement(db, "UPDATE users SET password_hash = ? WHERE name = ?").bind(hash).bind(name).run();
  return sqlite3_changes(db.db) > 0;
}

bool AccountStore::setPinHash(std::string_view name, std::string_view hash) {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement(db, "UPDATE users SET pin_hash = ? WHERE name = ?").bind(hash).bind(name).run();
  return sqlite3_changes(db.db) > 0;
}

bool AccountStore::remove(std::string_view name) {
  bool removed = false;
  store_.transaction([&] {
    auto& db = *store_.impl_;
    Statement(db, "DELETE FROM sessions WHERE user = ?").bind(name).run();
    Statement(db, "DELETE FROM users WHERE name = ?").bind(name).run();
    removed = sqlite3_changes(db.db) > 0;
  });
  return removed;
}

std::size_t AccountStore::administratorCount() const {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement s(db, "SELECT count(*) FROM users WHERE role = 'administrator'");
  s.step();
  return static_cast<std::size_t>(s.integer(0));
}

void AccountStore::addSession(const Session& session) {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement(db,
            "INSERT INTO sessions (selector, secret_hash, user, created, expires, revoked, identity) "
            "VALUES (?, ?, ?, ?, ?, ?, ?)")
      .bind(session.selector)
      .bindBlob(session.secret_hash)
      .bind(session.user)
      .bind(session.created)
      .bind(session.expires)
      .bind(session.revoked)
      .bind(session.identity)
      .run();
}

std::optional<Session> AccountStore::session(std::string_view selector) const {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement s(
      db, "SELECT selector, secret_hash, user, created, expires, revoked, identity FROM sessions WHERE selector = ?");
  s.bind(selector);
  if (!s.step()) return std::nullopt;
  return Session{s.text(0), s.text(1), s.text(2), s.integer(3), s.integer(4), s.optionalInteger(5), s.text(6)};
}

std::size_t AccountStore::revoke(std::string_view selector, TimeMs now) {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement(db, "UPDATE sessions SET revoked = ? WHERE selector = ? AND revoked IS NULL AND expires > ?")
      .bind(now)
      .bind(selector)
      .bind(now)
      .run();
  return static_cast<std::size_t>(sqlite3_changes(db.db));
}

std::size_t AccountStore::revokeAll(std::string_view user, TimeMs now, std::string_view except_selector) {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement(db, "UPDATE sessions SET revoked = ? WHERE user = ? AND selector != ? AND revoked IS NULL AND expires > ?")
      .bind(now)
      .bind(user)
      .bind(except_selector)
      .bind(now)
      .run();
  return static_cast<std::size_t>(sqlite3_changes(db.db));
}

Attempts AccountStore::attempts(std::string_view key) const {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement s(db, "SELECT failures, last_failure FROM throttle WHERE key = ?");
  s.bind(key);
  if (!s.step()) return {};
  return {static_cast<int>(s.integer(0)), s.integer(1)};
}

void AccountStore::setAttempts(std::string_view key, const Attempts& attempts) {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement(db, "INSERT OR REPLACE INTO throttle (key, failures, last_failure) VALUES (?, ?, ?)")
      .bind(key)
      .bind(static_cast<std::int64_t>(attempts.failures))
      .bind(attempts.last_failure)
      .run();
}

void AccountStore::clearAttempts(std::string_view key) {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement(db, "DELETE FROM throttle WHERE key = ?").bind(key).run();
}

std::int64_t AccountStore::appendAudit(const AuditEntry& e) {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement(db, "INSERT INTO audit (time, kind, who, identity, robot, detail) VALUES (?, ?, ?, ?, ?, ?)")
      .bind(e.time)
      .bind(e.kind)
      .bind(e.who)
      .bind(e.identity)
      .bind(e.robot)
      .bind(e.detail)
      .run();
  return sqlite3_last_insert_rowid(db.db);
}

std::vector<AuditEntry> AccountStore::auditSince(TimeMs since, std::size_t limit) const {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement s(db,
              "SELECT seq, time, kind, who, identity, robot, detail FROM audit WHERE time >= ? ORDER BY seq LIMIT ?");
  s.bind(since).bind(static_cast<std::int64_t>(limit));
  std::vector<AuditEntry> entries;
  while (s.step())
    entries.push_back({s.integer(0), s.integer(1), s.text(2), s.text(3), s.text(4), s.text(5), s.text(6)});
  return entries;
}

std::vector<TimeMs> AccountStore::auditTimes(std::string_view kind, TimeMs since, std::size_t limit) const {
  auto& db = *store_.impl_;
  std::lock_guard lock(db.mutex);
  Statement s(db, "SELECT time FROM audit WHERE kind = ? AND time >= ? ORDER BY time DESC LIMIT ?");
  s.bind(kind).bind(since).bind(static_cast<std::int64_t>(limit));
  std::vector<TimeMs> times;
  while (s.step()) times.push_back(s.integer(0));
  return times;
}

}  // namespace cobot::store
