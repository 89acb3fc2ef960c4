// The SQLite connection the store's tables share (internal to server/store): the connection
// with its file name for error messages, prepared statements cached per connection, and
// TaskStore's implementation, which AccountStore uses too (one database file, one lock).
#pragma once

#include "common/time.h"
#include "server/store/task_store.h"

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

namespace cobot::store {

// The open SQLite connection and the file it belongs to, for error messages.
struct Database {
  // A prepared statement kept for the connection's life: parsing a statement cost more than
  // running it (a booking runs the same few statements every time).
  struct Cached {
    sqlite3_stmt* stmt = nullptr;
    bool in_use = false;
  };

  std::filesystem::path path;
  sqlite3* db = nullptr;
  mutable std::unordered_map<std::string, Cached> statements;

  Database() = default;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database() {
    for (auto& [sql, cached] : statements) sqlite3_finalize(cached.stmt);
    if (db) sqlite3_close_v2(db);
  }

  [[noreturn]] void fail(std::string_view what) const {
    throw StoreError(path.string() + ": " + std::string(what) + ": " + (db ? sqlite3_errmsg(db) : "out of memory"));
  }

  void exec(const char* sql) const {
    char* error = nullptr;
    if (sqlite3_exec(db, sql, nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string message = error ? error : sqlite3_errmsg(db);
      sqlite3_free(error);
      throw StoreError(path.string() + ": " + message);
    }
  }
};

// A prepared statement with positional binding and typed column access. It is taken from the
// connection's cache (and reset into it afterwards) unless that one is in use already.
class Statement {
 public:
  Statement(const Database& store, const std::string& sql) : store_(store) {
    auto [it, added] = store.statements.try_emplace(sql);
    if (!added && !it->second.in_use) {
      cached_ = &it->second;
      cached_->in_use = true;
      stmt_ = cached_->stmt;
      return;
    }
    if (sqlite3_prepare_v2(store.db, sql.c_str(), static_cast<int>(sql.size()), &stmt_, nullptr) != SQLITE_OK) {
      if (added) store.statements.erase(it);
      store.fail("cannot prepare '" + sql.substr(0, 60) + "'");
    }
    if (added) {
      cached_ = &it->second;
      cached_->stmt = stmt_;
      cached_->in_use = true;
    }
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() {
    if (!cached_) {
      sqlite3_finalize(stmt_);
      return;
    }
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
    cached_->in_use = false;
  }

  Statement& bind(std::int64_t value) {
    check(sqlite3_bind_int64(stmt_, ++next_, value));
    return *this;
  }
  Statement& bind(std::string_view value) {
    check(sqlite3_bind_text(stmt_, ++next_, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Statement& bind(const std::optional<TimeMs>& value) {
    check(value ? sqlite3_bind_int64(stmt_, ++next_, *value) : sqlite3_bind_null(stmt_, ++next_));
    return *this;
  }
  Statement& bindBlob(std::string_view value) {
    check(sqlite3_bind_blob(stmt_, ++next_, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT));
    return *this;
  }

  // Steps once: true when a row is available.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    store_.fail("statement failed");
  }
  void run() {
    while (step()) {}
  }

  std::int64_t integer(int col) const { return sqlite3_column_int64(stmt_, col); }
  std::optional<std::int64_t> optionalInteger(int col) const {
    if (sqlite3_column_type(stmt_, col) == SQLITE_NULL) return std::nullopt;
    return integer(col);
  }
  std::string text(int col) const {
    const auto* data = static_cast<const char*>(sqlite3_column_blob(stmt_, col));
    return data ? std::string(data, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))) : std::string();
  }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) store_.fail("cannot bind a parameter");
  }

  const Database& store_;
  sqlite3_stmt* stmt_ = nullptr;
  Database::Cached* cached_ = nullptr;  // null: a statement of its own, finalized at the end
  int next_ = 0;
};

struct TaskStore::Impl : Database {
  mutable std::recursive_mutex mutex;
  int transaction_depth = 0;
  int schema_version = 0;
};

}  // namespace cobot::store
