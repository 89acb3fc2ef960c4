// The server's view of its robots: their latest status (pose, current task, what they carry,
// ETA), whether each is alive, and the grace a robot that went silent (DDS liveliness lost) or
// never reported gets before it is given up. It decides only who is alive; what that means for
// the plan (re-planning a returned robot's schedule, moving a lost robot's tasks) is the
// booking service's.
//
// Single-threaded, no middleware, no clock: every call takes `now` (fleet time).
#pragma once

#include "common/fleet.h"
#include "server/booking/fleet_state.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cobot::server {

class FleetTracker {
 public:
  // `robots`: the configured fleet, each available until it is seen lost.
  FleetTracker(std::vector<RobotState> robots, TimeMs lost_grace);

  // The fleet's lifetime starts: configured robots never heard from count their grace from here
  // (restore(), or the first due() without it).
  void start(TimeMs now) { started_at_ = now; }

  enum class Arrival {
    Known,     // a robot that was alive already: its state is updated
    Joined,    // a robot not configured, heard for the first time
    Returned,  // a robot that had been given up
  };
  // Takes a robot's status as its state. An empty id changes nothing (Known).
  Arrival onStatus(const RobotStatus& status, TimeMs now);
  // Starts the grace period of a robot that went silent (a lost robot, one already silent or an
  // unknown one: nothing).
  void onLost(const std::string& robot, TimeMs now);
  // The robots whose grace ended by `now`: silent that long, or configured and never heard from
  // that long after the start. Each is marked not alive and returned once.
  std::vector<std::string> takeGivenUp(TimeMs now);

  const std::map<std::string, RobotState>& robots() const { return robots_; }
  const RobotState* find(const std::string& id) const;
  // Every robot's state, alive or not, by id.
  std::vector<RobotState> list() const;

 private:
  std::map<std::string, RobotState> robots_;
  TimeMs lost_grace_;
  std::optional<TimeMs> started_at_;
};

}  // namespace cobot::server
