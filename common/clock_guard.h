// Which fleet clock samples a follower takes. The fleet clock only moves forward, so one forged
// or corrupt sample far in the future would stop a robot's control loop (it waits for times
// that no longer come) and date everything the server writes. A follower therefore takes the
// first sample as its anchor, and after that a sample no further ahead of the anchor than the
// clock could have run since (the wall time since the anchor at the anchor's rate, 5 % more,
// plus `slack`; a clock that runs as fast as it can says rate 0, taken as `unpaced_rate`). The
// bound is from the anchor, not from the last sample, so small steps cannot add up, and the rate
// a sample claims does not widen it. A bigger jump (a simulator started again with a later
// epoch) is taken, as the new anchor, once samples in a row have agreed with it the same way,
// each ahead of the one before, for `confirm_for` of wall time and at least `confirmations`
// samples (a clock that is really there keeps running; a burst of forged samples, even equal
// ones, is cut off by the next sample of the real clock). Samples behind the clock are not taken (it never goes back).
// Pure: the caller gives the wall time.
#pragma once

#include "common/time.h"

#include <chrono>
#include <optional>

namespace cobot {

class ClockGuard {
 public:
  using Wall = std::chrono::steady_clock::time_point;
  struct Options {
    TimeMs slack = 5'000;                         // fleet ms beyond what the clock could have run
    int confirmations = 3;                        // samples in a row that make a bigger jump real,
    std::chrono::milliseconds confirm_for{1000};  // over at least this much wall time
    double unpaced_rate = 10'000.0;               // the rate taken for a clock that says 0 (as fast as it can)
  };
  explicit ClockGuard(Options options) : options_(options) {}
  ClockGuard() : ClockGuard(Options{}) {}

  enum class Verdict { Take, Behind, TooFarAhead };
  Verdict check(TimeMs sample, double rate, Wall wall);

 private:
  struct Mark {
    TimeMs time = 0;
    double rate = 1.0;
    Wall wall{};
  };
  // Whether `sample` at `wall` is a time the clock could have reached since `from`.
  bool reachable(const Mark& from, TimeMs sample, Wall wall) const;

  Options options_;
  std::optional<Mark> anchor_;
  TimeMs last_ = 0;           // the newest sample taken
  std::optional<Mark> jump_;  // a bigger jump being confirmed: its newest sample
  Wall jump_since_{};         // when its first sample came
  int jump_seen_ = 0;
};

}  // namespace cobot
