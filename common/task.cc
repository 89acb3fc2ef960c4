#include "common/task.h"

#include "common/text.h"
#include "common/utf8.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <set>

namespace cobot {
namespace {

std::string normalized(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '-' || c == '_' || c == ' ') continue;
    out.push_back(asciiLower(c));
  }
  return out;
}

bool hasControlChars(std::string_view s, bool allow_newlines) {
  return std::any_of(s.begin(), s.end(), [&](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    if (allow_newlines && (c == '\n' || c == '\t')) return false;
    return c < 0x20 || c == 0x7f;
  });
}

std::optional<FieldError> checkPlace(std::string_view field, const std::string& place, const Map& map,
                                     const TaskLimits& limits) {
  if (place.empty()) return FieldError{std::string(field), "missing: this task type needs a place"};
  if (auto e = checkText(field, place, limits.max_name)) return e;
  if (!map.findPlace(place))
    return FieldError{std::string(field), "unknown place '" + place + "' on map '" + map.name() + "'"};
  return std::nullopt;
}

bool plausibleEmail(std::string_view email) {
  const auto at = email.find('@');
  return at != std::string_view::npos && at > 0 && at + 1 < email.size() &&
         email.find('@', at + 1) == std::string_view::npos && email.find(' ') == std::string_view::npos &&
         email.find('.', at) != std::string_view::npos;
}

}  // namespace

std::optional<FieldError> checkText(std::string_view field, std::string_view value, std::size_t max,
                                    bool allow_newlines) {
  if (value.size() > max)
    return FieldError{std::string(field),
                      "too long: " + std::to_string(value.size()) + " bytes, at most " + std::to_string(max)};
  if (auto bad = firstInvalidUtf8(value)) return FieldError{std::string(field), describeInvalidUtf8(value, *bad)};
  if (hasControlChars(value, allow_newlines)) return FieldError{std::string(field), "contains control characters"};
  return std::nullopt;
}

std::string_view toString(TaskType type) {
  switch (type) {
    case TaskType::GoToLocation: return "GoToLocation";
    case TaskType::DeliverObject: return "DeliverObject";
    case TaskType::DeliverMessage: return "DeliverMessage";
    case TaskType::Telepresence: return "Telepresence";
    case TaskType::MultiObjectDeliver: return "MultiObjectDeliver";
  }
  return "?";
}

std::string_view toString(TaskStatus status) {
  switch (status) {
    case TaskStatus::Pending: return "pending";
    case TaskStatus::Scheduled: return "scheduled";
    case TaskStatus::Active: return "active";
    case TaskStatus::Completed: return "completed";
    case TaskStatus::Cancelled: return "cancelled";
    case TaskStatus::Failed: return "failed";
  }
  return "?";
}

std::string_view toString(StopAction action) { return action == StopAction::Pickup ? "pickup" : "dropoff"; }

std::optional<TaskType> parseTaskType(std::string_view text) {
  const std::string n = normalized(text);
  for (TaskType t : kAllTaskTypes)
    if (n == normalized(toString(t))) return t;
  if (n == "goto" || n == "go") return TaskType::GoToLocation;
  if (n == "deliver" || n == "delivery" || n == "escort") return TaskType::DeliverObject;
  if (n == "message") return TaskType::DeliverMessage;
  if (n == "multi" || n == "multideliver") return TaskType::MultiObjectDeliver;
  return std::nullopt;
}

std::optional<TaskStatus> parseTaskStatus(std::string_view text) {
  const std::string n = normalized(text);
  for (TaskStatus s : {TaskStatus::Pending, TaskStatus::Scheduled, TaskStatus::Active, TaskStatus::Completed,
                       TaskStatus::Cancelled, TaskStatus::Failed})
    if (n == toString(s)) return s;
  return std::nullopt;
}

std::optional<StopAction> parseStopAction(std::string_view text) {
  const std::string n = normalized(text);
  if (n == "pickup" || n == "load") return StopAction::Pickup;
  if (n == "dropoff" || n == "drop" || n == "unload" || n == "deliver") return StopAction::Dropoff;
  return std::nullopt;
}

bool isTerminal(TaskStatus status) {
  return status == TaskStatus::Completed || status == TaskStatus::Cancelled || status == TaskStatus::Failed;
}

std::optional<FieldError> checkWindowTimes(const Task& task, bool allow_unset) {
  for (auto [field, t] : {std::pair{"start_time", task.window_start}, {"end_time", task.window_end}}) {
    if (allow_unset && t == 0) continue;
    if (!isSaneTime(t))
      return FieldError{field, "out of range: " + formatIso8601(t) + " is not between " + formatIso8601(kEarliestTime) +
                                   " and " + formatIso8601(kLatestTime)};
  }
  return std::nullopt;
}

std::vector<std::string> placesOf(const Task& task) {
  std::vector<std::string> out;
  if (task.type == TaskType::MultiObjectDeliver) {
    for (const auto& s : task.stops) out.push_back(s.place);
    if (!task.destination.empty()) out.push_back(task.destination);
    return out;
  }
  if (task.type == TaskType::DeliverObject) out.push_back(task.start_location);
  out.push_back(task.destination);
  return out;
}

std::optional<FieldError> validateTask(const Task& task, const Map& map, TimeMs now, const TaskLimits& limits) {
  const auto type_value = static_cast<int>(task.type);
  if (type_value < 0 || type_value > static_cast<int>(TaskType::MultiObjectDeliver))
    return FieldError{"task_type", "unknown task type " + std::to_string(type_value)};

  if (auto e = checkText("owner_name", task.owner_name, limits.max_name)) return e;
  if (task.owner_name.empty()) return FieldError{"owner_name", "missing: every task needs an owner"};
  if (auto e = checkText("owner_email", task.owner_email, limits.max_name)) return e;
  if (!task.owner_email.empty() && !plausibleEmail(task.owner_email))
    return FieldError{"owner_email", "not an email address: '" + task.owner_email + "'"};
  if (auto e = checkText("object_name", task.object, limits.max_name)) return e;
  if (auto e = checkText("message", task.message, limits.max_message, true)) return e;
  // Places a type does not need are still stored and shown: the same checks.
  if (auto e = checkText("start_location", task.start_location, limits.max_name)) return e;
  if (auto e = checkText("destination", task.destination, limits.max_name)) return e;
  if (task.type != TaskType::MultiObjectDeliver && !task.stops.empty())
    return FieldError{"stops", "only a MultiObjectDeliver has stops"};

  if (auto e = checkWindowTimes(task)) return e;
  if (task.window_end <= task.window_start)
    return FieldError{"end_time", "window ends (" + formatIso8601(task.window_end) + ") before it starts (" +
                                      formatIso8601(task.window_start) + ")"};
  if (task.window_end <= now)
    return FieldError{"end_time", "window is in the past: it ended " + formatIso8601(task.window_end) + ", now is " +
                                      formatIso8601(now)};
  if (task.window_end - task.window_start > limits.max_window)
    return FieldError{"end_time", "window longer than " + std::to_string(limits.max_window / kHourMs) + " hours"};
  if (task.priority < limits.min_priority || task.priority > limits.max_priority)
    return FieldError{"priority", "must be between " + std::to_string(limits.min_priority) + " and " +
                                      std::to_string(limits.max_priority) + ", got " + std::to_string(task.priority)};

  switch (task.type) {
    case TaskType::GoToLocation:
    case TaskType::Telepresence: return checkPlace("destination", task.destination, map, limits);
    case TaskType::DeliverMessage:
      if (auto e = checkPlace("destination", task.destination, map, limits)) return e;
      if (task.message.empty()) return FieldError{"message", "missing: DeliverMessage needs a message"};
      return std::nullopt;
    case TaskType::DeliverObject:
      if (auto e = checkPlace("start_location", task.start_location, map, limits)) return e;
      if (auto e = checkPlace("destination", task.destination, map, limits)) return e;
      if (task.object.empty()) return FieldError{"object_name", "missing: DeliverObject needs an object"};
      return std::nullopt;
    case TaskType::MultiObjectDeliver: {
      if (task.stops.empty()) return FieldError{"stops", "missing: MultiObjectDeliver needs stops"};
      if (task.stops.size() > limits.max_stops)
        return FieldError{"stops", "too many: " + std::to_string(task.stops.size()) + ", at most " +
                                       std::to_string(limits.max_stops)};
      std::set<std::string> picked;
      for (std::size_t i = 0; i < task.stops.size(); ++i) {
        const auto& stop = task.stops[i];
        const std::string field = "stops[" + std::to_string(i) + "]";
        if (auto e = checkPlace(field + ".place", stop.place, map, limits)) return e;
        if (auto e = checkText(field + ".object_name", stop.object, limits.max_name)) return e;
        if (stop.object.empty()) return FieldError{field + ".object_name", "missing: every stop names its object"};
        if (stop.action == StopAction::Pickup && !picked.insert(stop.object).second)
          return FieldError{field + ".object_name", "object '" + stop.object + "' picked up twice"};
      }
      if (!task.destination.empty())
        if (auto e = checkPlace("destination", task.destination, map, limits)) return e;
      return std::nullopt;
    }
  }
  return std::nullopt;
}

void canonicalizePlaces(Task& task, const Map& map) {
  auto canon = [&](std::string& name) {
    if (name.empty()) return;
    if (const Place* p = map.findPlace(name)) name = p->id;
  };
  canon(task.start_location);
  canon(task.destination);
  for (auto& s : task.stops) canon(s.place);
}

}  // namespace cobot
