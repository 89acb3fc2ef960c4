#include "common/dds/clock_follower.h"

#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "common/log.h"

#include <thread>

namespace cobot::dds {

ClockFollower::ClockFollower(Node& node, SimClock& clock) : clock_(clock) {
  reader_ = node.reader<msg::SimClock>(topics::kSimClock, qos::kClock, [this](const msg::SimClock& c) {
    switch (guard_.check(c.sim_time_ms(), c.rate(), std::chrono::steady_clock::now())) {
      case ClockGuard::Verdict::Take: clock_.set(c.sim_time_ms(), c.rate()); break;
      case ClockGuard::Verdict::Behind: break;
      case ClockGuard::Verdict::TooFarAhead:
        if (std::uint64_t held = 0; refusals_.admit("ahead", held))
          log::warn("refused a sample on {}: {} is further ahead of the fleet clock ({}) than it could have run{}",
                    topics::kSimClock, formatIso8601(c.sim_time_ms()), formatIso8601(clock_.now()),
                    log::heldBack(held));
        break;
    }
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

bool ClockFollower::waitForClockUnless(const std::atomic<bool>& stop) const {
  if (clock_.started()) return true;
  log::info("waiting for the simulator's clock");
  while (!stop) {
    if (waitForClock(std::chrono::seconds(1))) return true;
  }
  return false;
}

}  // namespace cobot::dds
