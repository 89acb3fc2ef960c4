// What the server knows about each robot: where it is, what it does and carries (from its
// status) and whether it is alive (DDS liveliness), as FleetTracker keeps it; and how a booking
// tied a task to a robot.
#pragma once

#include "common/fleet.h"
#include "common/geometry.h"

#include <optional>
#include <string>
#include <vector>

namespace cobot::server {

struct RobotState {
  std::string id;
  Pose2 pose;                          // last reported (or configured start) pose
  bool alive = true;                   // configured robots count as available until seen lost
  bool seen = false;                   // a status has arrived
  std::optional<TimeMs> silent_since;  // liveliness lost at this time; given up after a grace
  TaskId current_task = 0;             // what the robot says it executes
  std::vector<std::string> carrying;   // objects on board: that task cannot be preempted
  TimeMs last_status = 0;
  TimeMs eta = 0;
};

// How a booking tied a task to a robot; kept for the task's life (stored with the task, so a
// restart restores it).
enum class Pin {
  None,        // any robot
  Robot,       // this robot, anywhere in its order (after-current, a preempted task)
  RobotFirst,  // this robot, first (a NEW_TASK_NOW booking until it starts)
};

}  // namespace cobot::server
