// The website's one piece of state of its own: browser sessions. A session is a random id (the
// HttpOnly cookie), a random CSRF token the pages send back on every change, and the server's
// token from the sign-in it stands for (with the user and role the server's reply named). A
// session ends at sign-out, after `idle` without use, or when the table is full (the least
// recently used goes). Thread-safe; the caller passes the (steady) time.
#pragma once

#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace cobot::web {

struct Session {
  std::string id;     // 64 hex digits
  std::string csrf;   // 64 hex digits
  std::string token;  // the server's token (common/accounts.h)
  std::string user;
  bool administrator = false;
  long long expires = 0;  // the token's expiry on the fleet's clock (ms), as the server said
};

// 2 * `bytes` hex digits from the system's CSPRNG (libsodium).
std::string randomHex(std::size_t bytes);
// Constant-time comparison of two secrets.
bool sameSecret(std::string_view a, std::string_view b);

class SessionTable {
 public:
  using Clock = std::chrono::steady_clock;
  explicit SessionTable(std::chrono::seconds idle = std::chrono::hours(12), std::size_t capacity = 10000)
      : idle_(idle), capacity_(capacity) {}

  Session create(std::string token, std::string user, bool administrator, long long expires, Clock::time_point now);
  // The live session with this id (and its use is noted); nullopt if unknown or idle too long.
  std::optional<Session> find(std::string_view id, Clock::time_point now);
  // Ends the session; what it was, if it existed.
  std::optional<Session> remove(std::string_view id);
  std::size_t size() const;

 private:
  struct Entry {
    Session session;
    Clock::time_point last_used;
  };
  std::chrono::seconds idle_;
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::map<std::string, Entry, std::less<>> entries_;
};

}  // namespace cobot::web
