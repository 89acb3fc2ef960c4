// Keeps a SimClock on the simulator's fleet clock topic: server and robots in simulation
// mode read time from it, so they run at the simulator's pace (up to many times real time).
#pragma once

#include "common/dds/node.h"
#include "common/time.h"

#include <chrono>
#include <memory>

namespace cobot::dds {

class ClockFollower {
 public:
  ClockFollower(Node& node, SimClock& clock);
  ~ClockFollower();
  // True once the first clock sample arrived.
  bool waitForClock(std::chrono::milliseconds timeout) const;

 private:
  SimClock& clock_;
  std::unique_ptr<Reader<msg::SimClock>> reader_;
};

}  // namespace cobot::dds
