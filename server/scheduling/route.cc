#include "server/scheduling/route.h"

#include <algorithm>
#include <limits>
#include <unordered_map>

namespace cobot::scheduling::detail {
namespace {

// Slack beyond any real horizon, so that sums of slack and waiting cannot overflow.
constexpr TimeMs kNoSlackLimit = TimeMs{1} << 60;

// The suffix and prefix aggregates of a profile whose pass succeeded.
template <typename At>
void finishProfile(const Problem& problem, At at, TimeMs end_slack, double cost, double delay, double travel,
                   RouteProfile& profile) {
  auto& nodes = profile.nodes;
  const std::size_t n = nodes.size() - 1;
  nodes[0].waited = 0;
  nodes[0].priority_sum = 0.0;
  nodes[0].priority_waited = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double priority = problem.tasks[at(k)].priority;
    nodes[k + 1].waited = nodes[k].waited + (nodes[k].start - nodes[k].arrival);
    nodes[k + 1].priority_sum = nodes[k].priority_sum + priority;
    nodes[k + 1].priority_waited = nodes[k].priority_waited + priority * static_cast<double>(nodes[k + 1].waited);
  }
  nodes[n].slack_min = end_slack + nodes[n].waited;
  nodes[n].load_min = std::numeric_limits<std::int64_t>::max();
  nodes[n].load_max = std::numeric_limits<std::int64_t>::min();
  for (std::size_t k = n; k-- > 0;) {
    nodes[k].slack_min =
        std::min(nodes[k + 1].slack_min, std::min(nodes[k].slack, kNoSlackLimit) + nodes[k + 1].waited);
    nodes[k].load_min = std::min(nodes[k + 1].load_min, nodes[k + 1].load);
    nodes[k].load_max = std::max(nodes[k + 1].load_max, nodes[k + 1].load);
  }
  profile.feasible = true;
  profile.cost = cost;
  profile.delay = delay;
  profile.travel = travel;
}

}  // namespace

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
  RouteProfile* profile = options.profile;
  if (profile) {
    profile->robot = robot;
    profile->feasible = false;
    profile->cost = kInfeasibleCost;
    profile->nodes.resize(n + 1);
  }
  const auto record = [&](std::size_t k) {  // the state before task k
    RouteProfile::Node& node = profile->nodes[k];
    node.depart = t;
    node.here = here;
    node.load = load;
    node.delay = delay;
    node.travel = travel_total;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t index = at(k);
    const Task& task = problem_.tasks[index];
    if (profile) record(k);
    if ((task.first && k != 0) || !allowed(index, robot)) return fail(k);
    load += task.demand;
    if (r.capacity && (load < 0 || load > *r.capacity)) return fail(k);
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
    if (profile) {
      RouteProfile::Node& node = profile->nodes[k];
      node.arrival = t + leg;
      node.start = start;
      node.slack = task.window_end - task.duration - start;
    }
    t = start + task.duration;
    here = task.exit;
    if (options.out) options.out->push_back({task.id, start, t});
  }
  if (profile) record(n);
  if (open_pairs != 0 && !options.prefix) return fail(n);
  TimeMs end_slack = kNoSlackLimit;
  if (r.end_location) {
    const TimeMs leg = travel(here, *r.end_location);
    if (leg == kNoPath || t + leg > r.end_by) return fail(n);
    if (n > 0) travel_total += static_cast<double>(leg);
    end_slack = std::min(r.end_by - (t + leg), kNoSlackLimit);
  }
  const double cost = combine(delay, travel_total, n > 0);
  if (profile) finishProfile(problem_, at, end_slack, cost, delay, travel_total, *profile);
  return cost;
}

double RouteEvaluator::combine(double delay, double travel, bool used) const {
  const Objective& objective = problem_.objective;
  return objective.delay * delay + objective.travel * travel + (used ? objective.vehicle : 0.0);
}

double RouteEvaluator::cost(std::size_t robot, std::span<const std::size_t> route) const {
  return walk(robot, route.size(), [&](std::size_t k) { return route[k]; }, {});
}

bool RouteEvaluator::feasiblePrefix(std::size_t robot, std::span<const std::size_t> route) const {
  return walk(robot, route.size(), [&](std::size_t k) { return route[k]; }, {.prefix = true}) != kInfeasibleCost;
}

double RouteEvaluator::costWithInsert(std::size_t robot, std::span<const std::size_t> route, std::size_t pos,
                                      std::size_t task) const {
  return walk(robot, route.size() + 1,
              [&](std::size_t k) { return k < pos    ? route[k]
                                          : k == pos ? task
                                                     : route[k - 1]; }, {});
}

double RouteEvaluator::costWithInsertPair(std::size_t robot, std::span<const std::size_t> route, std::size_t pickup_pos,
                                          std::size_t pickup, std::size_t delivery_pos, std::size_t delivery,
                                          std::size_t* failed_at) const {
  // Positions in the new route: route[0, pickup_pos), pickup, route[pickup_pos, delivery_pos),
  // delivery, route[delivery_pos, end).
  const std::size_t d = delivery_pos + 1;
  return walk(robot, route.size() + 2,
              [&](std::size_t k) {
                if (k < pickup_pos) return route[k];
                if (k == pickup_pos) return pickup;
                if (k < d) return route[k - 1];
                if (k == d) return delivery;
                return route[k - 2];
              },
              {.failed_at = failed_at});
}

void RouteEvaluator::profile(std::size_t robot, std::span<const std::size_t> route, RouteProfile& out) const {
  walk(robot, route.size(), [&](std::size_t k) { return route[k]; }, {.profile = &out});
}

double RouteEvaluator::finishFrom(const RouteProfile& profile, std::span<const std::size_t> route, std::size_t from,
                                  TimeMs t, Location here, std::int64_t load_change, double delay,
                                  double travel_total) const {
  const Robot& r = problem_.robots[profile.robot];
  const auto& nodes = profile.nodes;
  const std::size_t n = route.size();
  if (from == n) {
    if (r.end_location) {
      const TimeMs leg = travel(here, *r.end_location);
      if (leg == kNoPath || t + leg > r.end_by) return kInfeasibleCost;
      travel_total += static_cast<double>(leg);
    }
    return combine(delay, travel_total, true);
  }
  const RouteProfile::Node& next = nodes[from];
  if (from == 0 && problem_.tasks[route[0]].first) return kInfeasibleCost;
  if (r.capacity && load_change != 0 &&
      (next.load_min + load_change < 0 || next.load_max + load_change > *r.capacity)) {
    return kInfeasibleCost;
  }
  const TimeMs leg = travel(here, problem_.tasks[route[from]].entry);
  if (leg == kNoPath) return kInfeasibleCost;
  travel_total += static_cast<double>(leg) + (profile.travel - nodes[from + 1].travel);
  TimeMs shift = t + leg - next.arrival;  // of the arrival at route[from]
  if (shift > next.slack_min - next.waited) return kInfeasibleCost;
  double delay_change = 0.0;
  if (problem_.objective.delay != 0.0 && shift > 0) {
    // Task j >= from starts later by shift - (waited_{j+1} - waited_from) while that is > 0.
    const auto end =
        std::partition_point(nodes.begin() + static_cast<std::ptrdiff_t>(from) + 1, nodes.end(),
                             [&](const RouteProfile::Node& node) { return node.waited - next.waited < shift; });
    const RouteProfile::Node& last = *(end - 1);  // nodes[m]: m is the first task not delayed, or n
    delay_change = static_cast<double>(shift + next.waited) * (last.priority_sum - next.priority_sum) -
                   (last.priority_waited - next.priority_waited);
  } else if (problem_.objective.delay != 0.0 && shift < 0) {
    // Earlier: each task starts earlier down to its window start, and passes that on.
    for (std::size_t j = from; j < n && shift != 0; ++j) {
      const Task& task = problem_.tasks[route[j]];
      const TimeMs start = std::max(nodes[j].arrival + shift, task.window_start);
      shift = start - nodes[j].start;
      delay_change += task.priority * static_cast<double>(shift);
    }
  }
  delay += (profile.delay - next.delay) + delay_change;
  return combine(delay, travel_total, true);
}

// A pass through inserted tasks from a profiled state on.
struct RouteEvaluator::Pass {
  TimeMs t;
  Location here;
  std::int64_t load;
  double delay;
  double travel;

  explicit Pass(const RouteProfile::Node& node)
      : t(node.depart), here(node.here), load(node.load), delay(node.delay), travel(node.travel) {}

  // Does `task` next (its order and pin checked by the caller); false if it does not fit.
  bool visit(const RouteEvaluator& ev, const Robot& robot, const Task& task) {
    load += task.demand;
    if (robot.capacity && (load < 0 || load > *robot.capacity)) return false;
    const TimeMs leg = ev.travel(here, task.entry);
    if (leg == kNoPath) return false;
    const TimeMs start = std::max(t + leg, task.window_start);
    if (start + task.duration > task.window_end) return false;
    delay += task.priority * static_cast<double>(start - task.window_start);
    travel += static_cast<double>(leg);
    t = start + task.duration;
    here = task.exit;
    return true;
  }
};

double RouteEvaluator::costWithInsert(const RouteProfile& profile, std::span<const std::size_t> route, std::size_t pos,
                                      std::size_t task) const {
  const std::size_t robot = profile.robot;
  if (!profile.feasible) return costWithInsert(robot, route, pos, task);
  const Task& t = problem_.tasks[task];
  // Alone, one task of a pair leaves the route's pairs incomplete (the route has none open).
  if ((t.first && pos != 0) || !allowed(task, robot) || partner_[task]) return kInfeasibleCost;
  Pass pass(profile.nodes[pos]);
  if (!pass.visit(*this, problem_.robots[robot], t)) return kInfeasibleCost;
  return finishFrom(profile, route, pos, pass.t, pass.here, t.demand, pass.delay, pass.travel);
}

double RouteEvaluator::costWithInsertPair(const RouteProfile& profile, std::span<const std::size_t> route,
                                          std::size_t pickup_pos, std::size_t pickup, std::size_t delivery_pos,
                                          std::size_t delivery, std::size_t* failed_at) const {
  const std::size_t robot = profile.robot;
  if (!profile.feasible || partner_[pickup] != delivery || !is_pickup_[pickup]) {
    return costWithInsertPair(robot, route, pickup_pos, pickup, delivery_pos, delivery, failed_at);
  }
  const auto fail = [&](std::size_t k) {
    if (failed_at) *failed_at = k;
    return kInfeasibleCost;
  };
  const Robot& r = problem_.robots[robot];
  const auto& nodes = profile.nodes;
  const auto fits = [&](std::int64_t load) { return !r.capacity || (load >= 0 && load <= *r.capacity); };
  // The pickup, at pickup_pos in the new route.
  const Task& p = problem_.tasks[pickup];
  Pass pass(nodes[pickup_pos]);
  if ((p.first && pickup_pos != 0) || !allowed(pickup, robot) || !pass.visit(*this, r, p)) return fail(pickup_pos);
  // The tasks between, route[pickup_pos, delivery_pos), one later in the new route each,
  // carrying the pickup's load and its shift in time.
  if (pickup_pos < delivery_pos) {
    if (pickup_pos == 0 && problem_.tasks[route[0]].first) return fail(1);
    const TimeMs leg = travel(pass.here, problem_.tasks[route[pickup_pos]].entry);
    if (leg == kNoPath) return fail(pickup_pos + 1);
    TimeMs shift = pass.t + leg - nodes[pickup_pos].arrival;
    double delay_change = 0.0;
    const bool loads = r.capacity && p.demand != 0;
    for (std::size_t j = pickup_pos; j < delivery_pos && (shift != 0 || loads); ++j) {
      if (!fits(nodes[j + 1].load + p.demand)) return fail(j + 1);
      if (shift == 0) continue;
      const Task& task = problem_.tasks[route[j]];
      const TimeMs moved = std::max(nodes[j].arrival + shift, task.window_start);
      if (moved - nodes[j].start > nodes[j].slack) return fail(j + 1);
      shift = moved - nodes[j].start;
      delay_change += task.priority * static_cast<double>(shift);
    }
    pass.travel += static_cast<double>(leg) + (nodes[delivery_pos].travel - nodes[pickup_pos + 1].travel);
    pass.delay += (nodes[delivery_pos].delay - nodes[pickup_pos].delay) + delay_change;
    pass.t = nodes[delivery_pos].depart + shift;
    pass.here = nodes[delivery_pos].here;
    pass.load = nodes[delivery_pos].load + p.demand;
  }
  // The delivery, at delivery_pos + 1.
  const Task& q = problem_.tasks[delivery];
  if (q.first || !allowed(delivery, robot) || !pass.visit(*this, r, q)) return fail(delivery_pos + 1);
  const double cost =
      finishFrom(profile, route, delivery_pos, pass.t, pass.here, p.demand + q.demand, pass.delay, pass.travel);
  if (cost == kInfeasibleCost) return fail(route.size() + 2);
  return cost;
}

std::optional<std::vector<PlannedTask>> RouteEvaluator::times(std::size_t robot,
                                                              std::span<const std::size_t> route) const {
  std::vector<PlannedTask> out;
  out.reserve(route.size());
  if (walk(robot, route.size(), [&](std::size_t k) { return route[k]; }, {.out = &out}) == kInfeasibleCost) {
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
