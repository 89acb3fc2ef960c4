// Which fleet clock samples a follower takes. The fleet clock only moves forward, so one forged
// or corrupt sample far in the future would stop a robot's control loop (it waits for times
// that no longer come) and date everything the server writes. A follower therefore takes the
// first sample; after that, a sample no further ahead than the clock could have run since the
// last one taken (the wall time since then at twice the faster of the two rates, plus
// `slack`); and a bigger jump (a simulator started again with a later epoch) only once
// `confirmations` samples in a row agree with it the same way. Samples behind the clock are
// not taken (the clock never goes back). Pure: the caller gives the wall time.
#pragma once

#include "common/time.h"

#include <chrono>
#include <optional>

namespace cobot {

class ClockGuard {
 public:
  using Wall = std::chrono::steady_clock::time_point;
  struct Options {
    TimeMs slack = 5'000;  // fleet ms beyond what the clock could have run
    int confirmations = 3;  // samples in a row that make a bigger jump real
  };
  explicit ClockGuard(Options options) : options_(options) {}
  ClockGuard() : ClockGuard(Options{}) {}

  enum class Verdict { Take, Behind, TooFarAhead };
  Verdict check(TimeMs sample, double rate, Wall wall);

 private:
  // Whether `sample` (at `wall`, rate `rate`) is a time the clock at `from` could have reached.
  bool reachable(TimeMs from, double from_rate, Wall from_wall, TimeMs sample, double rate, Wall wall) const;

  Options options_;
  std::optional<TimeMs> last_;  // the last sample taken
  double last_rate_ = 1.0;
  Wall last_wall_{};
  std::optional<TimeMs> jump_;  // a bigger jump being confirmed: its newest sample
  double jump_rate_ = 1.0;
  Wall jump_wall_{};
  int jump_seen_ = 0;
};

}  // namespace cobot
