#include "common/fleet.h"

namespace cobot {

std::string_view toString(RobotMode mode) {
  switch (mode) {
    case RobotMode::Idle: return "idle";
    case RobotMode::Executing: return "executing";
    case RobotMode::Blocked: return "blocked";
    case RobotMode::InDialog: return "in-dialog";
    case RobotMode::Lost: return "lost";
    case RobotMode::Fault: return "fault";
  }
  return "?";
}

std::string_view toString(TaskEventKind kind) {
  switch (kind) {
    case TaskEventKind::Started: return "started";
    case TaskEventKind::ActionProgress: return "progress";
    case TaskEventKind::Completed: return "completed";
    case TaskEventKind::Failed: return "failed";
    case TaskEventKind::Cancelled: return "cancelled";
    case TaskEventKind::Preempted: return "preempted";
  }
  return "?";
}

}  // namespace cobot
