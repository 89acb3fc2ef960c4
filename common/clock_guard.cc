#include "common/clock_guard.h"

#include <algorithm>

namespace cobot {

bool ClockGuard::reachable(TimeMs from, double from_rate, Wall from_wall, TimeMs sample, double rate,
                           Wall wall) const {
  const double wall_ms = std::chrono::duration<double, std::milli>(wall - from_wall).count();
  const double could_run = std::max(0.0, wall_ms) * 2.0 * std::max({from_rate, rate, 1.0});
  return static_cast<double>(sample - from) <= could_run + static_cast<double>(options_.slack);
}

ClockGuard::Verdict ClockGuard::check(TimeMs sample, double rate, Wall wall) {
  if (last_ && sample < *last_) return Verdict::Behind;
  if (!last_ || reachable(*last_, last_rate_, last_wall_, sample, rate, wall)) {
    last_ = sample;
    last_rate_ = rate;
    last_wall_ = wall;
    jump_.reset();
    return Verdict::Take;
  }
  // A bigger jump: taken once enough samples in a row agree with it.
  if (jump_ && sample >= *jump_ && reachable(*jump_, jump_rate_, jump_wall_, sample, rate, wall))
    ++jump_seen_;
  else
    jump_seen_ = 1;
  jump_ = sample;
  jump_rate_ = rate;
  jump_wall_ = wall;
  if (jump_seen_ < options_.confirmations) return Verdict::TooFarAhead;
  last_ = sample;
  last_rate_ = rate;
  last_wall_ = wall;
  jump_.reset();
  return Verdict::Take;
}

}  // namespace cobot
