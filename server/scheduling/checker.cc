#include "server/scheduling/checker.h"

#include <algorithm>
#include <unordered_map>

namespace cobot::scheduling {
namespace {

std::string ms(TimeMs t) { return std::to_string(t) + " ms"; }

const Robot* robotById(const Problem& problem, const std::string& id) {
  for (const Robot& robot : problem.robots) {
    if (robot.id == id) return &robot;
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> checkSchedule(const Problem& problem, const Schedule& schedule) {
  std::vector<std::string> out;
  std::unordered_map<TaskId, const Task*> tasks;
  for (const Task& task : problem.tasks) tasks[task.id] = &task;
  std::unordered_map<TaskId, int> seen;
  std::unordered_map<std::string, int> plans_of;
  struct Place {
    std::string robot;
    std::size_t position = 0;
  };
  std::unordered_map<TaskId, Place> placed;

  for (const RobotPlan& plan : schedule.robots) {
    const Robot* robot = robotById(problem, plan.robot);
    if (!robot) {
      out.push_back("plan for unknown robot '" + plan.robot + "'");
      continue;
    }
    if (++plans_of[plan.robot] > 1) out.push_back("robot '" + plan.robot + "' has more than one plan");
    TimeMs free_at = std::max(robot->available_at, problem.now);
    Location here = robot->location;
    std::string previous = "its start";
    std::int64_t load = 0;
    for (std::size_t k = 0; k < plan.tasks.size(); ++k) {
      const PlannedTask& planned = plan.tasks[k];
      auto it = tasks.find(planned.id);
      if (it == tasks.end()) {
        out.push_back("robot '" + plan.robot + "': unknown task " + std::to_string(planned.id));
        continue;
      }
      const Task& task = *it->second;
      const std::string name = "task " + std::to_string(task.id);
      ++seen[task.id];
      placed[task.id] = {plan.robot, k};
      load += task.demand;
      if (robot->capacity && (load < 0 || load > *robot->capacity)) {
        out.push_back("robot '" + plan.robot + "' carries a load of " + std::to_string(load) + " after " + name +
                      ", outside [0, " + std::to_string(*robot->capacity) + "]");
      }
      if (task.robot && *task.robot != plan.robot) {
        out.push_back(name + " is pinned to '" + *task.robot + "' but planned on '" + plan.robot + "'");
      }
      if (task.first && k != 0) {
        out.push_back(name + " must be first on '" + plan.robot + "' but is at position " + std::to_string(k));
      }
      if (planned.start < task.window_start) {
        out.push_back(name + " starts at " + ms(planned.start) + ", before its window start " + ms(task.window_start));
      }
      if (planned.end != planned.start + task.duration) {
        out.push_back(name + " planned for " + ms(planned.end - planned.start) + ", its service takes " +
                      ms(task.duration));
      }
      if (planned.start + task.duration > task.window_end) {
        out.push_back(name + " ends at " + ms(planned.start + task.duration) + ", after its window end " +
                      ms(task.window_end));
      }
      const TimeMs leg = problem.travel(here, task.entry);
      if (leg == kNoPath) {
        out.push_back(name + " on '" + plan.robot + "': no path from " + previous);
      } else if (planned.start < free_at + leg) {
        out.push_back(name + " on '" + plan.robot + "' starts at " + ms(planned.start) + " but cannot arrive from " +
                      previous + " before " + ms(free_at + leg));
      }
      free_at = std::max(free_at, planned.start + task.duration);
      here = task.exit;
      previous = name;
    }
    if (robot->end_location) {
      const TimeMs leg = problem.travel(here, *robot->end_location);
      if (leg == kNoPath || free_at + leg > robot->end_by) {
        out.push_back("robot '" + plan.robot + "' cannot be back at its end location by " + ms(robot->end_by));
      }
    }
  }
  for (const PickupDelivery& pair : problem.pairs) {
    auto p = placed.find(pair.pickup), d = placed.find(pair.delivery);
    if (p == placed.end() || d == placed.end()) continue;  // reported as planned 0 times below
    const std::string name = "pickup " + std::to_string(pair.pickup) + " and delivery " + std::to_string(pair.delivery);
    if (p->second.robot != d->second.robot) {
      out.push_back(name + " are on different robots ('" + p->second.robot + "', '" + d->second.robot + "')");
    } else if (p->second.position > d->second.position) {
      out.push_back(name + ": the delivery comes before the pickup on '" + p->second.robot + "'");
    }
  }
  for (const Task& task : problem.tasks) {
    const int count = seen[task.id];
    if (count != 1) {
      out.push_back("task " + std::to_string(task.id) + " is planned " + std::to_string(count) + " times");
    }
  }
  return out;
}

double objectiveOf(const Problem& problem, const Schedule& schedule) {
  std::unordered_map<TaskId, const Task*> tasks;
  for (const Task& task : problem.tasks) tasks[task.id] = &task;
  double delay = 0.0;
  double travel = 0.0;
  double vehicles = 0.0;
  for (const RobotPlan& plan : schedule.robots) {
    const Robot* robot = robotById(problem, plan.robot);
    if (!robot || plan.tasks.empty()) continue;
    vehicles += 1.0;
    Location here = robot->location;
    for (const PlannedTask& planned : plan.tasks) {
      const Task& task = *tasks.at(planned.id);
      delay += task.priority * static_cast<double>(planned.start - task.window_start);
      travel += static_cast<double>(problem.travel(here, task.entry));
      here = task.exit;
    }
    if (robot->end_location) travel += static_cast<double>(problem.travel(here, *robot->end_location));
  }
  const Objective& o = problem.objective;
  return o.delay * delay + o.travel * travel + o.vehicle * vehicles;
}

}  // namespace cobot::scheduling
