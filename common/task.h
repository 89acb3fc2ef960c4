// The task model: the paper's Table 2 task descriptor plus status, robot, planned times,
// priority, message text and the stops of a MultiObjectDeliver; and its validation, which
// names the offending field and why.
#pragma once

#include "common/map.h"
#include "common/time.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cobot {

using TaskId = std::int64_t;

enum class TaskType { GoToLocation, DeliverObject, DeliverMessage, Telepresence, MultiObjectDeliver };
enum class TaskStatus { Pending, Scheduled, Active, Completed, Cancelled, Failed };
enum class StopAction { Pickup, Dropoff };

inline constexpr TaskType kAllTaskTypes[] = {TaskType::GoToLocation, TaskType::DeliverObject, TaskType::DeliverMessage,
                                             TaskType::Telepresence, TaskType::MultiObjectDeliver};

std::string_view toString(TaskType type);      // "GoToLocation"
std::string_view toString(TaskStatus status);  // "pending"
std::string_view toString(StopAction action);  // "pickup"
// Accepts the canonical name in any case, and short forms: "goto", "deliver", "message",
// "telepresence", "multi" (also with '-' or '_').
std::optional<TaskType> parseTaskType(std::string_view text);
std::optional<TaskStatus> parseTaskStatus(std::string_view text);
std::optional<StopAction> parseStopAction(std::string_view text);

// A finished task never changes again.
bool isTerminal(TaskStatus status);

struct TaskStop {
  std::string place;
  StopAction action = StopAction::Dropoff;
  std::string object;
  bool operator==(const TaskStop&) const = default;
};

struct Task {
  TaskId id = 0;
  TaskType type = TaskType::GoToLocation;
  std::string start_location;  // DeliverObject: where the object is picked up
  std::string destination;
  TimeMs window_start = 0;
  TimeMs window_end = 0;  // the task must be finished by then
  std::string object;
  std::string owner_name;
  std::string owner_email;
  std::string message;          // DeliverMessage
  std::vector<TaskStop> stops;  // MultiObjectDeliver
  int priority = 1;             // 1..10
  TaskStatus status = TaskStatus::Pending;
  std::string robot;
  TimeMs planned_start = 0;
  TimeMs planned_end = 0;

  bool operator==(const Task&) const = default;
};

// Places a task visits, in the order it visits them (MultiObjectDeliver: the stops as given).
std::vector<std::string> placesOf(const Task& task);

struct FieldError {
  std::string field;   // "destination", "end_time", "stops[2].place", ...
  std::string reason;  // "unknown place 'Room 9999'"
  std::string message() const { return field + ": " + reason; }
  bool operator==(const FieldError&) const = default;
};

struct TaskLimits {
  std::size_t max_name = 128;      // place names, owner, object, email
  std::size_t max_message = 1000;  // DeliverMessage text
  std::size_t max_stops = 12;
  int min_priority = 1;
  int max_priority = 10;
  TimeMs max_window = 7 * 24 * kHourMs;
};

// Whether the window's start and end are times the fleet takes (common/time.h: years 2000 to
// 2200), so that arithmetic on them cannot overflow; with `allow_unset`, 0 ("not given") passes.
std::optional<FieldError> checkWindowTimes(const Task& task, bool allow_unset = false);

// A text field from outside: at most `max` bytes, valid UTF-8, no control characters (but
// newlines and tabs where `allow_newlines`). The error names `field`.
std::optional<FieldError> checkText(std::string_view field, std::string_view value, std::size_t max,
                                    bool allow_newlines = false);

// Checks a booked task against the map at time `now`: a known type's required fields
// (destination, start place and object for DeliverObject, message for DeliverMessage,
// stops for MultiObjectDeliver), every place known to the map, a window within the sane time
// range that ends after it starts and after `now`, sizes within limits, every text strict UTF-8
// (common/utf8.h) without control characters. Returns the first problem found.
std::optional<FieldError> validateTask(const Task& task, const Map& map, TimeMs now, const TaskLimits& limits = {});

// Replaces every place name of the task by its canonical id (aliases -> "7405"). Call after
// validateTask succeeded.
void canonicalizePlaces(Task& task, const Map& map);

}  // namespace cobot
