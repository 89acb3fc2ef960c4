// A rate limit for log lines, apart from the logging facade (common/log.h) so that a core's
// header can hold one without pulling spdlog in.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>

namespace cobot::log {

// Keeps a flood of like lines (refused samples, refused events) from filling the disk: at most
// `burst` lines per key in each `period` of wall time. The lines held back are counted, and the
// next line let through for that key says how many there were (heldBack()). Keys must come from
// a small fixed set (a topic, a kind of refusal), never from what a sender chose. Thread-safe.
class Throttle {
 public:
  explicit Throttle(std::chrono::steady_clock::duration period = std::chrono::seconds(10), int burst = 5);
  // Whether a line for `key` may be written now; `held_back` is set to the lines for it that were
  // not written since the last one that was.
  bool admit(std::string_view key, std::uint64_t& held_back);

 private:
  struct Window {
    std::chrono::steady_clock::time_point start;
    int written = 0;
    std::uint64_t held_back = 0;
  };
  std::chrono::steady_clock::duration period_;
  int burst_;
  std::mutex mutex_;
  std::map<std::string, Window, std::less<>> windows_;
};

// " (12 more like it not logged)", or "" for none.
std::string heldBack(std::uint64_t count);

}  // namespace cobot::log
