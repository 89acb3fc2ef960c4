// What the server and the robots tell each other, as core types: each robot's schedule
// (with a rising revision), its live status, and the events of the tasks it carries out; and
// what an operator tells a robot directly: where it is.
#pragma once

#include "common/booking.h"
#include "common/geometry.h"
#include "common/task.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cobot {

struct RobotSchedule {
  std::string robot;
  std::int64_t revision = 0;
  TimeMs computed_at = 0;
  std::vector<Task> tasks;  // in execution order, with planned times
  bool operator==(const RobotSchedule&) const = default;
};

enum class RobotMode { Idle, Executing, Blocked, InDialog, Lost, Fault };
std::string_view toString(RobotMode mode);

struct RobotStatus {
  std::string robot;
  TimeMs stamp = 0;
  Pose2 pose;
  double pose_confidence = 0.0;
  RobotMode mode = RobotMode::Idle;
  TaskId current_task = 0;
  TaskType current_task_type = TaskType::GoToLocation;
  std::string current_action;
  std::string destination;
  TimeMs eta = 0;
  std::vector<std::string> objects_carried;
  std::int64_t schedule_revision = 0;
  bool operator==(const RobotStatus&) const = default;
};

enum class TaskEventKind { Started, ActionProgress, Completed, Failed, Cancelled, Preempted };
std::string_view toString(TaskEventKind kind);

struct TaskEvent {
  std::string robot;
  TaskId task_id = 0;
  TaskEventKind kind = TaskEventKind::Started;
  int action_index = 0;
  std::string action;
  std::string detail;
  TimeMs stamp = 0;
  bool operator==(const TaskEvent&) const = default;
};

// An operator's word on where a robot is (`cobotctl pose`): the robot starts its localization
// again there and answers with its estimate right after. Correlated like the booking requests
// (client_id, request_id); a repeated request id is answered again, not applied twice.
struct SetPoseRequest {
  std::string client_id;
  std::string request_id;
  std::string robot;
  Pose2 pose;                // map frame
  double sigma_xy = 0.0;     // metres, how far off the pose may be; 0: the robot's default
  double sigma_theta = 0.0;  // radians; 0: the robot's default
  bool operator==(const SetPoseRequest&) const = default;
};

struct SetPoseReply {
  std::string client_id;
  std::string request_id;
  std::string robot;
  ReplyStatus status = ReplyStatus::Success;  // Invalid with a reason: off the map, bad sigma
  std::string reason;
  Pose2 pose;  // the robot's estimate right after the reset
  bool operator==(const SetPoseReply&) const = default;
};

// "ID@PLACE": a robot and the place it starts at (cobot-server's and cobot-sim's --robot, and
// fleet files); nothing when the '@' or either part is missing. The place is as written (an id,
// name or alias, for Map::findPlace).
struct RobotAt {
  std::string robot;
  std::string place;
};
std::optional<RobotAt> parseRobotAt(std::string_view text);

}  // namespace cobot
