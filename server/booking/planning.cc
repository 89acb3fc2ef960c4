#include "server/booking/planning.h"

#include <algorithm>
#include <unordered_map>

namespace cobot::server {
namespace {

using scheduling::kNoPath;
using scheduling::Location;

// An active task that runs late must not make every other booking infeasible: its window is
// widened by this much beyond what remains of it.
constexpr TimeMs kActiveSlack = 24 * kHourMs;

bool carriesObjectOf(const RobotState& robot, const Task& task) {
  if (robot.carrying.empty()) return false;
  if (task.type == TaskType::DeliverObject)
    return std::find(robot.carrying.begin(), robot.carrying.end(), task.object) != robot.carrying.end();
  return task.type == TaskType::MultiObjectDeliver;
}

}  // namespace

Planner::Planner(const TravelOracle& oracle, scheduling::ServiceTimes times)
    : oracle_(oracle), times_(std::move(times)) {
  times_.validate();
}

PlanningProblem Planner::build(TimeMs now, const std::vector<RobotState>& robots,
                               const std::vector<PlannedTaskInput>& tasks) const {
  const Map& map = oracle_.map();
  const std::size_t places = map.places().size();
  PlanningProblem out;
  scheduling::Problem& p = out.problem;
  p.now = now;

  std::vector<const RobotState*> alive;
  for (const auto& r : robots)
    if (r.alive) alive.push_back(&r);
  std::unordered_map<std::string, std::size_t> robot_index;
  for (std::size_t i = 0; i < alive.size(); ++i) robot_index[alive[i]->id] = i;

  // Locations: the map's places, then one per robot (where it is now).
  const std::size_t n = places + alive.size();
  p.travel.ms.assign(n, std::vector<TimeMs>(n, kNoPath));
  for (std::size_t i = 0; i < places; ++i)
    for (std::size_t j = 0; j < places; ++j) p.travel.ms[i][j] = oracle_.placeTravelTime(i, j).value_or(kNoPath);
  for (std::size_t r = 0; r < alive.size(); ++r) {
    const Location from = places + r;
    p.travel.ms[from][from] = 0;
    const auto& row = travelFrom(*alive[r]);
    std::copy(row.begin(), row.end(), p.travel.ms[from].begin());
    p.robots.push_back({alive[r]->id, from, now, std::nullopt, std::numeric_limits<TimeMs>::max()});
  }

  const scheduling::TravelFunction place_travel = [&](Location a, Location b) -> std::optional<TimeMs> {
    if (a >= places || b >= places) return std::nullopt;
    return oracle_.placeTravelTime(a, b);
  };

  std::vector<bool> running;  // per task of the problem: already started on its robot
  for (const auto& input : tasks) {
    const Task& t = input.task;
    auto index = [&](const std::string& id) { return map.indexOf(id); };
    scheduling::TaskShape shape;
    shape.type = t.type;
    shape.window_start = t.window_start;
    shape.window_end = t.window_end;
    std::string missing;
    if (t.type == TaskType::MultiObjectDeliver) {
      for (const auto& s : t.stops) {
        auto i = index(s.place);
        if (!i) missing = s.place;
        shape.stops.push_back({i.value_or(0), s.action, s.object, 0});
      }
    } else {
      auto d = index(t.destination);
      if (!d) missing = t.destination;
      shape.destination = d.value_or(0);
      if (t.type == TaskType::DeliverObject) {
        auto from = index(t.start_location);
        if (!from) missing = t.start_location;
        shape.pickup = from;
      }
    }
    if (!missing.empty()) {
      out.unplannable[t.id] = "place '" + missing + "' is not on the map";
      continue;
    }

    scheduling::Task st;
    st.id = t.id;
    st.window_start = t.window_start;
    st.window_end = t.window_end;
    st.priority = t.priority;

    const RobotState* runner = nullptr;
    if (t.status == TaskStatus::Active && robot_index.count(t.robot)) runner = alive[robot_index[t.robot]];

    if (runner && carriesObjectOf(*runner, t) && t.type == TaskType::DeliverObject) {
      // The object is on board: what remains is the trip to the destination and the handover.
      shape.type = TaskType::GoToLocation;
      shape.pickup.reset();
    }
    auto block = scheduling::makeBlock(shape, times_, place_travel);
    if (auto* why = std::get_if<std::string>(&block)) {
      out.unplannable[t.id] = *why;
      continue;
    }
    const auto& b = std::get<scheduling::Block>(block);
    st.entry = b.entry;
    st.exit = b.exit;
    st.duration = b.duration;
    if (runner && carriesObjectOf(*runner, t) && t.type == TaskType::DeliverObject) st.duration += times_.unload;
    st.stop_order = b.order;

    if (runner) {
      // Already started: it stays first on its robot (unless a NEW_TASK_NOW booking preempted
      // it, in which case the caller has turned it back into a scheduled, pinned task).
      st.robot = runner->id;
      st.first = true;
      st.window_start = std::min(t.window_start, now);
      st.window_end = std::max(t.window_end, now + st.duration + kActiveSlack);
    } else if (input.pin != Pin::None && robot_index.count(input.pin_robot)) {
      st.robot = input.pin_robot;
      st.first = input.pin == Pin::RobotFirst;
    }
    p.tasks.push_back(st);
    running.push_back(runner != nullptr);
  }
  keepOneFirstPerRobot(p.tasks, running);
  return out;
}

// A robot has one first task: the one it runs, else the newest NEW_TASK_NOW booking (the trial,
// id -1, else the highest id); the others stay pinned to it, not first. Two come about when a
// second NOW booking arrives before the robot started the first, or a robot reports starting
// another task while a NOW booking waits; the solver refuses a problem with both.
void Planner::keepOneFirstPerRobot(std::vector<scheduling::Task>& tasks, const std::vector<bool>& running) {
  std::unordered_map<std::string, std::size_t> chosen;
  const auto better = [&](std::size_t a, std::size_t b) {
    if (running[a] != running[b]) return running[a];
    if ((tasks[a].id < 0) != (tasks[b].id < 0)) return tasks[a].id < 0;
    return tasks[a].id > tasks[b].id;
  };
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (!tasks[i].first) continue;
    auto [it, added] = chosen.try_emplace(*tasks[i].robot, i);
    if (added) continue;
    std::size_t& kept = it->second;
    if (better(i, kept)) {
      tasks[kept].first = false;
      kept = i;
    } else {
      tasks[i].first = false;
    }
  }
}

const std::vector<TimeMs>& Planner::travelFrom(const RobotState& robot) const {
  const Vec2 from = robot.pose.position();
  auto& row = robot_rows_[robot.id];
  if (!row.ms.empty() && row.from == from) return row.ms;
  const auto& places = oracle_.map().places();
  row.from = from;
  row.ms.resize(places.size());
  for (std::size_t j = 0; j < places.size(); ++j)
    row.ms[j] = oracle_.travelTimeFromRobot(from, places[j].pose.position()).value_or(kNoPath);
  return row.ms;
}

std::vector<Task> Planner::apply(const scheduling::Schedule& schedule, std::vector<Task> tasks) {
  std::unordered_map<TaskId, Task*> by_id;
  for (auto& t : tasks) by_id[t.id] = &t;
  applyTo(schedule, [&](TaskId id) {
    auto it = by_id.find(id);
    return it == by_id.end() ? nullptr : it->second;
  });
  return tasks;
}

void Planner::applyTo(const scheduling::Schedule& schedule, const std::function<Task*(TaskId)>& task_of) {
  for (const auto& plan : schedule.robots) {
    for (const auto& pt : plan.tasks) {
      Task* t = task_of(pt.id);
      if (!t) continue;
      t->robot = plan.robot;
      if (t->status != TaskStatus::Active) {
        t->planned_start = pt.start;
        t->status = TaskStatus::Scheduled;
      }
      t->planned_end = pt.end;
    }
  }
}

std::map<std::string, std::vector<Task>> Planner::perRobot(const scheduling::Schedule& schedule,
                                                           const std::vector<Task>& tasks) {
  std::unordered_map<TaskId, const Task*> by_id;
  for (const auto& t : tasks) by_id[t.id] = &t;
  std::map<std::string, std::vector<Task>> out;
  for (const auto& plan : schedule.robots) {
    auto& list = out[plan.robot];
    for (const auto& pt : plan.tasks)
      if (auto it = by_id.find(pt.id); it != by_id.end()) list.push_back(*it->second);
  }
  return out;
}

}  // namespace cobot::server
