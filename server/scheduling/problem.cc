#include "server/scheduling/problem.h"

#include <cmath>
#include <unordered_map>
#include <unordered_set>

namespace cobot::scheduling {
namespace {

std::string at(std::string_view list, std::size_t i, std::string_view field = {}) {
  std::string out = std::string(list) + "[" + std::to_string(i) + "]";
  if (!field.empty()) out.append(".").append(field);
  return out;
}

// Times and durations of a problem are bounded so that the solvers' sums of them (a start plus
// travel plus a duration, a route's total) cannot overflow: 0 up to kLatestTime (year 2200).
bool inRange(TimeMs t) { return t >= 0 && t <= kLatestTime; }
std::string outOfRange(TimeMs t) {
  return "out of range: " + std::to_string(t) + " ms is not between 0 and " + std::to_string(kLatestTime) +
         " (year 2200)";
}

}  // namespace

std::optional<Invalid> validateProblem(const Problem& problem) {
  const std::size_t n = problem.travel.size();
  if (n == 0) return Invalid{"travel", "the travel matrix is empty"};
  if (!inRange(problem.now)) return Invalid{"now", outOfRange(problem.now)};
  for (std::size_t i = 0; i < n; ++i) {
    if (problem.travel.ms[i].size() != n) {
      return Invalid{at("travel", i), "row has " + std::to_string(problem.travel.ms[i].size()) + " entries, expected " +
                                          std::to_string(n)};
    }
    for (std::size_t j = 0; j < n; ++j) {
      const TimeMs t = problem.travel.ms[i][j];
      if (t < 0) return Invalid{at("travel", i) + "[" + std::to_string(j) + "]", "negative travel time"};
      if (t != kNoPath && !inRange(t)) return Invalid{at("travel", i) + "[" + std::to_string(j) + "]", outOfRange(t)};
    }
  }
  const Objective& o = problem.objective;
  for (double w : {o.delay, o.travel, o.vehicle}) {
    if (!(w >= 0.0) || !std::isfinite(w) || w > 1e15) return Invalid{"objective", "weights must be between 0 and 1e15"};
  }
  if (problem.robots.empty()) return Invalid{"robots", "no robots"};
  std::unordered_map<std::string, std::size_t> robots;
  for (std::size_t r = 0; r < problem.robots.size(); ++r) {
    const Robot& robot = problem.robots[r];
    if (robot.id.empty()) return Invalid{at("robots", r, "id"), "empty"};
    if (!robots.emplace(robot.id, r).second)
      return Invalid{at("robots", r, "id"), "duplicate robot '" + robot.id + "'"};
    if (robot.location >= n)
      return Invalid{at("robots", r, "location"), "no such location " + std::to_string(robot.location)};
    if (robot.end_location && *robot.end_location >= n) {
      return Invalid{at("robots", r, "end_location"), "no such location " + std::to_string(*robot.end_location)};
    }
    if (robot.capacity && *robot.capacity < 0) return Invalid{at("robots", r, "capacity"), "negative"};
    if (!inRange(robot.available_at)) return Invalid{at("robots", r, "available_at"), outOfRange(robot.available_at)};
    if (robot.end_by != std::numeric_limits<TimeMs>::max() && !inRange(robot.end_by))
      return Invalid{at("robots", r, "end_by"), outOfRange(robot.end_by)};
  }
  std::unordered_map<TaskId, std::size_t> ids;
  std::unordered_set<std::string> robots_with_first;
  for (std::size_t i = 0; i < problem.tasks.size(); ++i) {
    const Task& task = problem.tasks[i];
    if (!ids.emplace(task.id, i).second)
      return Invalid{at("tasks", i, "id"), "duplicate task id " + std::to_string(task.id)};
    if (task.entry >= n) return Invalid{at("tasks", i, "entry"), "no such location " + std::to_string(task.entry)};
    if (task.exit >= n) return Invalid{at("tasks", i, "exit"), "no such location " + std::to_string(task.exit)};
    if (task.duration < 0) return Invalid{at("tasks", i, "duration"), "negative"};
    if (!inRange(task.duration)) return Invalid{at("tasks", i, "duration"), outOfRange(task.duration)};
    if (!inRange(task.window_start)) return Invalid{at("tasks", i, "window"), "start " + outOfRange(task.window_start)};
    if (!inRange(task.window_end)) return Invalid{at("tasks", i, "window"), "end " + outOfRange(task.window_end)};
    if (task.window_end < task.window_start) return Invalid{at("tasks", i, "window"), "ends before it starts"};
    if (!(task.priority >= 0.0) || !std::isfinite(task.priority))
      return Invalid{at("tasks", i, "priority"), "must be finite and non-negative"};
    if (task.priority > 1e6) return Invalid{at("tasks", i, "priority"), "must be at most 1e6"};
    if (task.demand < -1'000'000'000 || task.demand > 1'000'000'000)
      return Invalid{at("tasks", i, "demand"), "must be between -1e9 and 1e9"};
    if (task.robot && !robots.contains(*task.robot))
      return Invalid{at("tasks", i, "robot"), "unknown robot '" + *task.robot + "'"};
    if (task.first) {
      if (!task.robot) return Invalid{at("tasks", i, "first"), "a first task must be pinned to a robot"};
      if (!robots_with_first.insert(*task.robot).second) {
        return Invalid{at("tasks", i, "first"), "robot '" + *task.robot + "' already has a first task"};
      }
    }
  }
  std::unordered_set<TaskId> paired;
  for (std::size_t k = 0; k < problem.pairs.size(); ++k) {
    const PickupDelivery& pair = problem.pairs[k];
    if (pair.pickup == pair.delivery) return Invalid{at("pairs", k), "pickup and delivery are the same task"};
    for (auto [id, field] : {std::pair{pair.pickup, "pickup"}, {pair.delivery, "delivery"}}) {
      if (!ids.contains(id)) return Invalid{at("pairs", k, field), "no task with id " + std::to_string(id)};
      if (!paired.insert(id).second)
        return Invalid{at("pairs", k, field), "task " + std::to_string(id) + " is in another pair"};
    }
    const Task& pickup = problem.tasks[ids.at(pair.pickup)];
    const Task& delivery = problem.tasks[ids.at(pair.delivery)];
    if (pickup.robot != delivery.robot) return Invalid{at("pairs", k), "pickup and delivery are pinned differently"};
    if (delivery.first)
      return Invalid{at("pairs", k, "delivery"), "a delivery cannot be first: its pickup comes before it"};
  }
  if (problem.new_task && !ids.contains(*problem.new_task)) {
    return Invalid{"new_task", "no task with id " + std::to_string(*problem.new_task)};
  }
  return std::nullopt;
}

std::optional<std::size_t> findTask(const Problem& problem, TaskId id) {
  for (std::size_t i = 0; i < problem.tasks.size(); ++i) {
    if (problem.tasks[i].id == id) return i;
  }
  return std::nullopt;
}

}  // namespace cobot::scheduling
