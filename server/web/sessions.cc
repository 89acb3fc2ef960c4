#include "server/web/sessions.h"

#include <sodium.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace cobot::web {

std::string randomHex(std::size_t bytes) {
  if (sodium_init() < 0) throw std::runtime_error("libsodium cannot be initialized");
  std::vector<unsigned char> raw(bytes);
  randombytes_buf(raw.data(), raw.size());
  std::string hex(2 * bytes + 1, '\0');
  sodium_bin2hex(hex.data(), hex.size(), raw.data(), raw.size());
  hex.pop_back();
  return hex;
}

bool sameSecret(std::string_view a, std::string_view b) {
  if (a.size() != b.size() || a.empty()) return false;
  return sodium_memcmp(a.data(), b.data(), a.size()) == 0;
}

Session SessionTable::create(std::string token, std::string user, bool administrator, long long expires,
                             Clock::time_point now) {
  Session s{randomHex(32), randomHex(32), std::move(token), std::move(user), administrator, expires};
  std::lock_guard lock(mutex_);
  while (entries_.size() >= capacity_ && !entries_.empty()) {
    auto oldest = std::min_element(entries_.begin(), entries_.end(), [](const auto& a, const auto& b) {
      return a.second.last_used < b.second.last_used;
    });
    entries_.erase(oldest);
  }
  entries_[s.id] = {s, now};
  return s;
}

std::optional<Session> SessionTable::find(std::string_view id, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(id);
  if (it == entries_.end()) return std::nullopt;
  if (now - it->second.last_used > idle_) {
    entries_.erase(it);
    return std::nullopt;
  }
  it->second.last_used = now;
  return it->second.session;
}

std::optional<Session> SessionTable::remove(std::string_view id) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(id);
  if (it == entries_.end()) return std::nullopt;
  Session s = std::move(it->second.session);
  entries_.erase(it);
  return s;
}

std::size_t SessionTable::size() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

}  // namespace cobot::web
