// The bridge between the fleet's tasks and the scheduler core: builds a scheduling::Problem
// from the open tasks (place names -> location indices, tasks -> blocks with service times,
// active tasks -> what remains of them, pins -> pinned/first), the robots' live state and the
// map's travel times; and writes a solution's robots and planned times back onto the tasks.
#pragma once

#include "common/task.h"
#include "common/travel_oracle.h"
#include "server/booking/fleet_state.h"
#include "server/scheduling/problem.h"
#include "server/scheduling/service.h"

#include <functional>
#include <map>
#include <string>
#include <unordered_map>
#include <variant>
#include <vector>

namespace cobot::server {

struct PlannedTaskInput {
  // Canonical place ids; status pending/scheduled/active. The caller's task, not a copy (a
  // booking builds a problem of every open task): it must outlive build().
  std::reference_wrapper<const Task> task;
  Pin pin = Pin::None;
  std::string pin_robot;
};

struct PlanningProblem {
  scheduling::Problem problem;
  // Tasks left out because no block could be built (no path, no stop order): id -> reason.
  std::map<TaskId, std::string> unplannable;
};

// Not thread-safe: build() caches robots' travel rows.
class Planner {
 public:
  Planner(const TravelOracle& oracle, scheduling::ServiceTimes times);

  // Robots that are not alive are left out; their tasks go to the others unless pinned.
  PlanningProblem build(TimeMs now, const std::vector<RobotState>& robots,
                        const std::vector<PlannedTaskInput>& tasks) const;

  // Writes robot, planned start/end and status (scheduled, or kept active) from the solution.
  // Tasks the solution does not mention are returned unchanged.
  static std::vector<Task> apply(const scheduling::Schedule& schedule, std::vector<Task> tasks);
  // The same in place: `task_of` gives the task of a planned id (nullptr: not one of ours).
  static void applyTo(const scheduling::Schedule& schedule, const std::function<Task*(TaskId)>& task_of);

  // The schedule a solution gives each robot (in execution order), for publishing.
  static std::map<std::string, std::vector<Task>> perRobot(const scheduling::Schedule& schedule,
                                                           const std::vector<Task>& tasks);

  const scheduling::ServiceTimes& serviceTimes() const { return times_; }

 private:
  // Travel times from where a robot is to every place: the oracle's point queries are the
  // costly part of a build, and a robot's pose only changes with its status.
  const std::vector<TimeMs>& travelFrom(const RobotState& robot) const;
  static void keepOneFirstPerRobot(std::vector<scheduling::Task>& tasks, const std::vector<bool>& running);

  const TravelOracle& oracle_;
  scheduling::ServiceTimes times_;
  struct RobotRow {
    Vec2 from;
    std::vector<TimeMs> ms;
  };
  mutable std::unordered_map<std::string, RobotRow> robot_rows_;
};

}  // namespace cobot::server
