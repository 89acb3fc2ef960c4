// Keeps a SimClock on the simulator's fleet clock topic: server and robots in simulation
// mode read time from it, so they run at the simulator's pace (up to many times real time).
// Samples go through a ClockGuard (common/clock_guard.h): one far ahead of what the clock could
// have run is refused (and logged), so a forged sample cannot stop the clock for good.
#pragma once

#include "common/clock_guard.h"
#include "common/dds/node.h"
#include "common/throttle.h"
#include "common/time.h"

#include <atomic>
#include <chrono>
#include <memory>

namespace cobot::dds {

class ClockFollower {
 public:
  ClockFollower(Node& node, SimClock& clock);
  ~ClockFollower();
  // True once the first clock sample arrived.
  bool waitForClock(std::chrono::milliseconds timeout) const;
  // A process on the fleet clock starts on it: waits (saying so in the log) until the first
  // sample arrived (true) or `stop` is set (false).
  bool waitForClockUnless(const std::atomic<bool>& stop) const;

 private:
  SimClock& clock_;
  ClockGuard guard_;  // the reader's callbacks come one at a time
  log::Throttle refusals_;
  std::unique_ptr<Reader<msg::SimClock>> reader_;
};

}  // namespace cobot::dds
