// Time for every process: int64 milliseconds since the Unix epoch, and the Clock a process is
// given. Cores take `now` or a Clock; only SystemClock reads wall time. In simulation the
// SimClock follows the simulator's clock topic, which may run faster than real time.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace cobot {

using TimeMs = std::int64_t;

constexpr TimeMs kSecondMs = 1000;
constexpr TimeMs kMinuteMs = 60 * kSecondMs;
constexpr TimeMs kHourMs = 60 * kMinuteMs;

// The times the fleet takes from outside (bookings, samples on the wire, files): from
// 2000-01-01 to 2200-01-01 UTC. Within this range sums of a few times and durations stay far
// from int64's limits, so the arithmetic on them cannot overflow.
constexpr TimeMs kEarliestTime = 946'684'800'000;
constexpr TimeMs kLatestTime = 7'258'118'400'000;
constexpr bool isSaneTime(TimeMs t) { return t >= kEarliestTime && t < kLatestTime; }
// a + b, or nothing where int64 would overflow.
std::optional<TimeMs> addTimes(TimeMs a, TimeMs b);

class Clock {
 public:
  virtual ~Clock() = default;
  virtual TimeMs now() const = 0;
  // Blocks until now() >= t or `wall_timeout` of real time has passed; true if t was reached.
  virtual bool waitUntil(TimeMs t, std::chrono::milliseconds wall_timeout) const = 0;
  // Sim seconds per wall second (1 for real time).
  virtual double rate() const { return 1.0; }
};

// Wall time.
class SystemClock final : public Clock {
 public:
  TimeMs now() const override;
  bool waitUntil(TimeMs t, std::chrono::milliseconds wall_timeout) const override;
};

// Time that is set from outside: the simulator's clock topic in a process, or a test.
// It never runs by itself; it only moves forward.
class SimClock final : public Clock {
 public:
  explicit SimClock(TimeMs start = 0) : now_(start) {}
  TimeMs now() const override;
  bool waitUntil(TimeMs t, std::chrono::milliseconds wall_timeout) const override;
  double rate() const override;
  // Moves the clock to t (ignored if t is earlier than now); wakes waiters.
  void set(TimeMs t, double rate = 1.0);
  void advance(TimeMs dt) { set(now() + dt, rate()); }
  // True once set() has been called at least once.
  bool started() const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  TimeMs now_;
  double rate_ = 1.0;
  bool started_ = false;
};

// "2026-12-12T14:30:00Z" (UTC, millisecond precision when not whole seconds).
std::string formatIso8601(TimeMs t);

// Parses an absolute ISO 8601 time ("2026-12-12T14:30", "...:00Z", "...+01:00"; without an
// offset it is UTC), a relative one ("+10m", "+90s", "+2h", "+1h30m", "now"), or a bare
// number of epoch milliseconds. Relative times are taken from `now` (the fleet's clock).
std::optional<TimeMs> parseTime(std::string_view text, TimeMs now);

}  // namespace cobot
