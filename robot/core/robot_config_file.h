// cobot-robot --config FILE: the robot's settings in YAML (deploy/robot.yaml lists every key with
// its default). Sections: how it reports and commands (periods, the server's timeout), the
// executive (asks), navigation (path follower, obstacle stop, stall handling), localization
// (scan matcher window and odometry noise) and dialog (timeouts, the Speak policy, tasks booked
// by dialog). Unknown keys and values that cannot work are ConfigErrors naming the file, the
// line and the key; what the file leaves out keeps its default. Command-line flags override it.
#pragma once

#include "common/config.h"
#include "robot/core/robot_controller.h"

#include <filesystem>

namespace cobot::robot {

// The settings of `root` (a file's top level, with a `robot:` section) applied over `config`;
// the robot's id and start stay as they are.
RobotConfig applyRobotConfig(const ConfigNode& root, RobotConfig config);
RobotConfig loadRobotConfig(const std::filesystem::path& file, RobotConfig defaults = {});

}  // namespace cobot::robot
