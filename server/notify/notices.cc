#include "server/notify/notices.h"

#include "common/text.h"

#include <algorithm>
#include <cctype>

namespace cobot::notify {
namespace {

bool sameName(std::string_view a, std::string_view b) { return equalsIgnoringAsciiCase(a, b); }

std::string inQuotes(std::string_view text) { return "'" + std::string(text) + "'"; }

// The shared frame of every notice: greeting, what happened, the task's particulars, signature.
std::optional<store::NewNotice> notice(const Task& task, std::string subject, const std::string& what,
                                       const std::string& closing) {
  if (task.owner_email.empty()) return std::nullopt;
  std::string body = task.owner_name.empty() ? "Hello,\n\n" : "Hello " + task.owner_name + ",\n\n";
  body += what + "\n\n";
  body += "  Task:    #" + std::to_string(task.id) + ", " + describeTask(task) + "\n";
  body += "  Window:  " + formatIso8601(task.window_start) + " to " + formatIso8601(task.window_end) + "\n";
  if (!task.robot.empty()) body += "  Robot:   " + task.robot + "\n";
  body += "\n" + closing + "\n\n-- \nCoBot fleet scheduling server\n";
  return store::NewNotice{task.owner_name, task.owner_email, std::move(subject), std::move(body)};
}

std::string taskRef(const Task& task) { return "CoBot task #" + std::to_string(task.id); }

}  // namespace

std::string describeTask(const Task& task) {
  switch (task.type) {
    case TaskType::GoToLocation: return "go to " + task.destination;
    case TaskType::DeliverObject:
      return "deliver " + inQuotes(task.object) + " from " + task.start_location + " to " + task.destination;
    case TaskType::DeliverMessage: return "deliver a message to " + task.destination;
    case TaskType::Telepresence: return "telepresence at " + task.destination;
    case TaskType::MultiObjectDeliver: {
      std::string text = "deliver " + std::to_string(task.stops.size()) + " stops:";
      for (std::size_t i = 0; i < task.stops.size(); ++i) {
        const auto& stop = task.stops[i];
        text += (i == 0 ? " " : ", ") + std::string(stop.action == StopAction::Pickup ? "pick up " : "drop off ") +
                inQuotes(stop.object) + " at " + stop.place;
      }
      return text;
    }
  }
  return std::string(toString(task.type));
}

std::optional<store::NewNotice> cancelNotice(const Task& task, std::string_view cancelled_by, TimeMs when) {
  const std::string who = sameName(cancelled_by, task.owner_name) ? "you" : std::string(cancelled_by);
  return notice(
      task, taskRef(task) + " was cancelled",
      "Your task #" + std::to_string(task.id) + " was cancelled by " + who + " at " + formatIso8601(when) + ".",
      "Nothing more will be done for it. You can book it again at any time.");
}

std::optional<store::NewNotice> failedNotice(const Task& task, std::string_view reason, TimeMs when) {
  return notice(
      task, taskRef(task) + " failed",
      "Your task #" + std::to_string(task.id) + " failed at " + formatIso8601(when) + ": " + std::string(reason) + ".",
      "Please book it again if you still need it.");
}

std::optional<store::NewNotice> infeasibleNotice(const Task& task, std::string_view reason, TimeMs when,
                                                 std::optional<TimeMs> earliest) {
  std::string closing = "It is no longer scheduled.";
  if (earliest) closing += " It would fit from " + formatIso8601(*earliest) + " on;";
  closing += earliest ? " please book that time or another window." : " Please book another window.";
  return notice(task, taskRef(task) + " can no longer be done in its window",
                "When the schedule was re-planned at " + formatIso8601(when) + ", your task #" +
                    std::to_string(task.id) + " no longer fitted its time window: " + std::string(reason) + ".",
                closing);
}

}  // namespace cobot::notify
