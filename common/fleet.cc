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

std::optional<RobotAt> parseRobotAt(std::string_view text) {
  const auto at = text.find('@');
  if (at == std::string_view::npos || at == 0 || at + 1 == text.size()) return std::nullopt;
  return RobotAt{std::string(text.substr(0, at)), std::string(text.substr(at + 1))};
}

}  // namespace cobot
