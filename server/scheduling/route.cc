#include "server/scheduling/route.h"

#include <algorithm>
#include <unordered_map>

namespace cobot::scheduling::detail {

RouteEvaluator::RouteEvaluator(const Problem& problem) : problem_(problem) {
  std::unordered_map<std::string, std::size_t> robot_index;
  for (std::size_t r = 0; r < problem.robots.size(); ++r) robot_index[problem.robots[r].id] = r;
  pinned_.reserve(problem.tasks.size());
  for (const Task& task : problem.tasks) {
    if (task.robot) {
      auto it = robot_index.find(*task.robot);
      pinned_.push_back(it == robot_index.end() ? std::optional<std::size_t>{} : it->second);
    } else {
      pinned_.push_back(std::nullopt);
    }
  }
  partner_.assign(problem.tasks.size(), std::nullopt);
  is_pickup_.assign(problem.tasks.size(), false);
  if (problem.pairs.empty()) return;
  std::unordered_map<TaskId, std::size_t> task_index;
  for (std::size_t i = 0; i < problem.tasks.size(); ++i) task_index[problem.tasks[i].id] = i;
  for (const PickupDelivery& pair : problem.pairs) {
    const std::size_t p = task_index.at(pair.pickup), d = task_index.at(pair.delivery);
    partner_[p] = d;
    partner_[d] = p;
    is_pickup_[p] = true;
  }
  seen_at_.assign(problem.tasks.size(), 0);
}

TimeMs RouteEvaluator::freeAt(std::size_t robot) const {
  return std::max(problem_.robots[robot].available_at, problem_.now);
}

template <typename At>
double RouteEvaluator::walk(std::size_t robot, std::size_t n, At at, const WalkOptions& options) const {
  const Robot& r = problem_.robots[robot];
  const Objective& objective = problem_.objective;
  TimeMs t = freeAt(robot);
  Location here = r.location;
  double delay = 0.0;
  double travel_total = 0.0;
  std::int64_t load = 0;
  std::size_t open_pairs = 0;
  const std::uint64_t walk = hasPairs() ? ++walks_ : 0;
  const auto fail = [&](std::size_t k) {
    if (options.failed_at) *options.failed_at = k;
    return kInfeasibleCost;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t index = at(k);
    const Task& task = problem_.tasks[index];
    if ((task.first && k != 0) || !allowed(index, robot)) return fail(k);
    if (r.capacity) {
      load += task.demand;
      if (load < 0 || load > *r.capacity) return fail(k);
    }
    if (const auto other = partner_[index]) {
      if (is_pickup_[index]) {
        seen_at_[index] = walk;
        ++open_pairs;
      } else {
        if (seen_at_[*other] != walk) return fail(k);
        --open_pairs;
      }
    }
    const TimeMs leg = travel(here, task.entry);
    if (leg == kNoPath) return fail(k);
    const TimeMs start = std::max(t + leg, task.window_start);
    if (start + task.duration > task.window_end) return fail(k);
    delay += task.priority * static_cast<double>(start - task.window_start);
    travel_total += static_cast<double>(leg);
    t = start + task.duration;
    here = task.exit;
    if (options.out) options.out->push_back({task.id, start, t});
  }
  if (open_pairs != 0 && !options.prefix) return fail(n);
  if (r.end_location) {
    const TimeMs leg = travel(here, *r.end_location);
    if (leg == kNoPath || t + leg > r.end_by) return fail(n);
    if (n > 0) travel_total += static_cast<double>(leg);
  }
  return objective.delay * delay + objective.travel * travel_total +
         (n > 0 ? objective.vehicle : 0.0);
}

double RouteEvaluator::cost(std::size_t robot, std::span<const std::size_t> route) const {
  return walk(robot, route.size(), [&](std::size_t k) { return route[k]; }, {});
}

bool RouteEvaluator::feasiblePrefix(std::size_t robot, std::span<const std::size_t> route) const {
  return walk(robot, route.size(), [&](std::size_t k) { return route[k]; }, {.prefix = true}) != kInfeasibleCost;
}

double RouteEvaluator::costWithInsert(std::size_t robot, std::span<const std::size_t> route,
                                      std::size_t pos, std::size_t task) const {
  return walk(
      robot, route.size() + 1,
      [&](std::size_t k) { return k < pos ? route[k] : k == pos ? task : route[k - 1]; }, {});
}

double RouteEvaluator::costWithInsertPair(std::size_t robot, std::span<const std::size_t> route,
                                          std::size_t pickup_pos, std::size_t pickup, std::size_t delivery_pos,
                                          std::size_t delivery, std::size_t* failed_at) const {
  // Positions in the new route: route[0, pickup_pos), pickup, route[pickup_pos, delivery_pos),
  // delivery, route[delivery_pos, end).
  const std::size_t d = delivery_pos + 1;
  return walk(
      robot, route.size() + 2,
      [&](std::size_t k) {
        if (k < pickup_pos) return route[k];
        if (k == pickup_pos) return pickup;
        if (k < d) return route[k - 1];
        if (k == d) return delivery;
        return route[k - 2];
      },
      {.failed_at = failed_at});
}

std::optional<std::vector<PlannedTask>> RouteEvaluator::times(
    std::size_t robot, std::span<const std::size_t> route) const {
  std::vector<PlannedTask> out;
  out.reserve(route.size());
  if (walk(robot, route.size(), [&](std::size_t k) { return route[k]; }, {.out = &out}) ==
      kInfeasibleCost) {
    return std::nullopt;
  }
  return out;
}

double RouteEvaluator::totalCost(const Routes& routes) const {
  double total = 0.0;
  for (std::size_t r = 0; r < routes.size(); ++r) total += cost(r, routes[r]);
  return total;
}

Schedule RouteEvaluator::schedule(const Routes& routes) const {
  Schedule out;
  for (std::size_t r = 0; r < problem_.robots.size(); ++r) {
    auto planned = times(r, routes[r]);
    out.robots.push_back({problem_.robots[r].id, planned ? std::move(*planned) : std::vector<PlannedTask>{}});
  }
  return out;
}

Routes RouteEvaluator::routesOf(const Schedule& schedule, std::vector<std::size_t>& missing) const {
  std::unordered_map<TaskId, std::size_t> task_index;
  for (std::size_t i = 0; i < problem_.tasks.size(); ++i) task_index[problem_.tasks[i].id] = i;
  std::vector<bool> placed(problem_.tasks.size(), false);
  Routes routes(problem_.robots.size());
  for (const RobotPlan& plan : schedule.robots) {
    auto robot = std::find_if(problem_.robots.begin(), problem_.robots.end(),
                              [&](const Robot& r) { return r.id == plan.robot; });
    if (robot == problem_.robots.end()) continue;
    Route& route = routes[static_cast<std::size_t>(robot - problem_.robots.begin())];
    for (const PlannedTask& planned : plan.tasks) {
      auto it = task_index.find(planned.id);
      if (it == task_index.end() || placed[it->second]) continue;
      placed[it->second] = true;
      route.push_back(it->second);
    }
  }
  for (std::size_t i = 0; i < placed.size(); ++i) {
    if (!placed[i]) missing.push_back(i);
  }
  return routes;
}

}  // namespace cobot::scheduling::detail
