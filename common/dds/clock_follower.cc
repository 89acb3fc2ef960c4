#include "common/dds/clock_follower.h"

#include "common/dds/qos.h"
#include "common/dds/topics.h"

#include <thread>

namespace cobot::dds {

ClockFollower::ClockFollower(Node& node, SimClock& clock) : clock_(clock) {
  reader_ = node.reader<msg::SimClock>(topics::kSimClock, qos::kClock, [this](const msg::SimClock& c) {
    clock_.set(c.sim_time_ms(), c.rate());
  });
}

ClockFollower::~ClockFollower() = default;

bool ClockFollower::waitForClock(std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!clock_.started()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace cobot::dds
