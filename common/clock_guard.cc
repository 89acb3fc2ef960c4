#include "common/clock_guard.h"

#include <algorithm>

namespace cobot {

bool ClockGuard::reachable(const Mark& from, TimeMs sample, Wall wall) const {
  const double wall_ms = std::max(0.0, std::chrono::duration<double, std::milli>(wall - from.wall).count());
  const double rate = std::max(from.rate > 0.0 ? from.rate : options_.unpaced_rate, 1.0);
  return static_cast<double>(sample - from.time) <= wall_ms * rate * 1.05 + static_cast<double>(options_.slack);
}

ClockGuard::Verdict ClockGuard::check(TimeMs sample, double rate, Wall wall) {
  if (!anchor_) {
    anchor_ = Mark{sample, rate, wall};
    last_ = sample;
    return Verdict::Take;
  }
  if (sample < last_) return Verdict::Behind;
  if (reachable(*anchor_, sample, wall)) {
    last_ = sample;
    jump_.reset();
    return Verdict::Take;
  }
  // A bigger jump: taken, as the new anchor, once enough samples in a row agree with it.
  if (jump_ && sample > jump_->time && reachable(*jump_, sample, wall)) {
    ++jump_seen_;
  } else {
    jump_seen_ = 1;
    jump_since_ = wall;
  }
  jump_ = Mark{sample, rate, wall};
  if (jump_seen_ < options_.confirmations || wall - jump_since_ < options_.confirm_for) return Verdict::TooFarAhead;
  anchor_ = jump_;
  last_ = sample;
  jump_.reset();
  return Verdict::Take;
}

}  // namespace cobot
