// The offer of an infeasible answer: a later window start (same length) at which the offending
// task fits beside the others, as a feasibility check of the problem with the window moved there
// finds it. Feasibility need not be monotone in the start (a later start can run into another
// task), so every candidate is checked, earliest first, and none is inferred from another.
//
// The search starts from a plan of the other tasks (the plan the solve started from, with what
// it lacks inserted, or a solve of the others alone), then:
//  1. the cheapest insertion of the task into that plan at each candidate, as a booking would be
//     placed: the first candidate where it goes in is an offer that the booking path will find;
//  2. the candidates before that one by the full check: the proven precheck, the exact searches
//     where they are quick (one robot: the dynamic program; several robots up to
//     kExactCheckTasks tasks: the exhaustive search), else a short heuristic run.
// The offer is proven the earliest on the grid when the refusal and every earlier candidate were
// proven infeasible.
#include "server/scheduling/internal.h"

#include <algorithm>
#include <initializer_list>

namespace cobot::scheduling {
namespace detail {
namespace {

// A heuristic check (problems too large for the exact ones) runs this many ruin-and-recreate
// iterations at most.
constexpr std::size_t kCheckIterations = 100;

SolveOptions checkOptions(const SolveOptions& options) {
  SolveOptions o = options;
  o.max_iterations = std::min(options.max_iterations.value_or(kCheckIterations), kCheckIterations);
  o.previous.reset();
  return o;
}

// See offerCandidates(); `plans` may hold nullptr.
std::vector<TimeMs> candidates(const RouteEvaluator& ev, std::size_t task,
                               std::initializer_list<const Schedule*> plans) {
  const Problem& p = ev.problem();
  const Task& o = p.tasks[task];
  std::vector<TimeMs> out;
  const auto reach = [&](TimeMs free, Location from) {
    const TimeMs leg = ev.travel(from, o.entry);
    if (leg != kNoPath && free + leg > o.window_start) out.push_back(free + leg);
  };
  const auto shares_robot = [&](std::size_t other) {
    for (std::size_t r = 0; r < ev.robotCount(); ++r)
      if (ev.allowed(task, r) && ev.allowed(other, r)) return true;
    return false;
  };
  for (std::size_t r = 0; r < ev.robotCount(); ++r)
    if (ev.allowed(task, r)) reach(ev.freeAt(r), p.robots[r].location);
  for (std::size_t j = 0; j < ev.taskCount(); ++j) {
    if (j == task || !shares_robot(j)) continue;
    const Task& t = p.tasks[j];
    std::optional<TimeMs> there;  // the first robot that can be at its entry
    for (std::size_t r = 0; r < ev.robotCount(); ++r) {
      const TimeMs leg = ev.allowed(j, r) ? ev.travel(p.robots[r].location, t.entry) : kNoPath;
      if (leg != kNoPath) there = std::min(there.value_or(leg + ev.freeAt(r)), leg + ev.freeAt(r));
    }
    if (there) reach(std::max(*there, t.window_start) + t.duration, t.exit);
    reach(t.window_end, t.exit);
  }
  for (const Schedule* plan : plans) {
    if (!plan) continue;
    for (const RobotPlan& route : plan->robots) {
      const auto robot =
          std::find_if(p.robots.begin(), p.robots.end(), [&](const Robot& r) { return r.id == route.robot; });
      if (robot == p.robots.end() || !ev.allowed(task, static_cast<std::size_t>(robot - p.robots.begin()))) continue;
      for (const PlannedTask& planned : route.tasks) {
        const auto k = findTask(p, planned.id);
        if (k && *k != task) reach(planned.end, p.tasks[*k].exit);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// A plan of every task but `task` and its partner, in the problem's task indices: `plan`'s
// orders with what they lack inserted, else a solve of the others alone (the heuristic, then
// the exact searches where quick). No routes: the others did not fit together, proven or not.
struct Others {
  std::optional<Routes> routes;
  bool proven_infeasible = false;
};

Others planOthers(const RouteEvaluator& ev, std::size_t task, const Schedule* plan, const SolveOptions& options,
                  const Deadline& deadline) {
  const Problem& problem = ev.problem();
  std::vector<bool> left_out(ev.taskCount(), false);
  left_out[task] = true;
  if (const auto partner = ev.partner(task)) left_out[*partner] = true;

  std::vector<std::size_t> missing;
  Routes routes = plan ? ev.routesOf(*plan, missing) : Routes(ev.robotCount());
  if (!plan)
    for (std::size_t i = 0; i < ev.taskCount(); ++i) missing.push_back(i);
  for (Route& route : routes) std::erase_if(route, [&](std::size_t i) { return left_out[i]; });
  std::erase_if(missing, [&](std::size_t i) { return left_out[i]; });
  if (insertMissing(ev, routes, missing)) return {std::move(routes), false};

  Problem rest = problem;
  std::vector<std::size_t> original;  // index in `rest` -> index in `problem`
  rest.tasks.clear();
  for (std::size_t i = 0; i < ev.taskCount(); ++i) {
    if (left_out[i]) continue;
    original.push_back(i);
    rest.tasks.push_back(problem.tasks[i]);
  }
  std::erase_if(rest.pairs, [&](const PickupDelivery& pair) {
    return pair.pickup == problem.tasks[task].id || pair.delivery == problem.tasks[task].id;
  });
  rest.new_task.reset();
  const RouteEvaluator rest_ev(rest);
  if (precheck(rest_ev)) return {std::nullopt, true};
  std::vector<std::size_t> dropped;
  const Routes start = plan ? rest_ev.routesOf(*plan, dropped) : Routes(rest_ev.robotCount());
  auto found = runHeuristic(rest_ev, options, deadline, &start);
  std::optional<Routes> found_routes;
  if (found.unassigned.empty()) {
    found_routes = std::move(found.routes);
  } else if (auto exact = solveExactly(rest_ev, true, deadline)) {
    if (!exact->routes) return {std::nullopt, true};
    found_routes = std::move(exact->routes);
  }
  if (!found_routes) return {};
  for (Route& route : *found_routes)
    for (std::size_t& i : route) i = original[i];
  return {std::move(found_routes), false};
}

enum class Verdict { Fits, Infeasible, Unknown };
struct Checked {
  Verdict verdict = Verdict::Unknown;
  Routes routes;  // Fits: the schedule found
};

// The full check of one moved problem: proven infeasible without search, the exact searches
// where quick, else the heuristic from `base` (the plan of the others) for a few iterations.
Checked check(const RouteEvaluator& ev, const Routes& base, const SolveOptions& options, const Deadline& deadline) {
  if (precheck(ev)) return {Verdict::Infeasible, {}};
  if (auto exact = solveExactly(ev, true, deadline)) {
    if (!exact->routes) return {Verdict::Infeasible, {}};
    return {Verdict::Fits, std::move(*exact->routes)};
  }
  auto found = runHeuristic(ev, options, deadline, &base);
  if (!found.unassigned.empty()) return {Verdict::Unknown, {}};
  return {Verdict::Fits, std::move(found.routes)};
}

// When the robot of a schedule found for a window starting at `start` reaches the task (at its
// entry) later than the task's own window start but before `start`: with the same routes a
// window starting then fits too (the tasks before it do not move, the ones after it not later).
std::optional<TimeMs> reachedEarlier(const RouteEvaluator& ev, const Routes& routes, std::size_t task, TimeMs own_start,
                                     TimeMs start) {
  const Problem& p = ev.problem();
  for (std::size_t r = 0; r < routes.size(); ++r) {
    const auto at = std::find(routes[r].begin(), routes[r].end(), task);
    if (at == routes[r].end()) continue;
    const auto planned = ev.times(r, routes[r]);
    const std::size_t k = static_cast<std::size_t>(at - routes[r].begin());
    if (!planned) return std::nullopt;
    const TimeMs free = k == 0 ? ev.freeAt(r) : (*planned)[k - 1].end;
    const Location from = k == 0 ? p.robots[r].location : p.tasks[routes[r][k - 1]].exit;
    const TimeMs arrival = free + ev.travel(from, p.tasks[task].entry);
    if (arrival > own_start && arrival < start) return arrival;
  }
  return std::nullopt;
}

struct Offer {
  std::optional<TimeMs> start;
  bool proven = false;
  std::string none;      // why there is no offer
  bool say_none = true;  // whether the reason does not say so already
};

Offer search(const RouteEvaluator& ev, std::size_t task, const Schedule* plan, bool refusal_proven,
             const SolveOptions& options, const Deadline& deadline) {
  const Problem& problem = ev.problem();
  const Task& o = problem.tasks[task];
  const TimeMs length = o.window_end - o.window_start;
  if (o.duration > length) return {std::nullopt, false, "its window is shorter than its service time", false};
  const SolveOptions check_options = checkOptions(options);
  const Others others = planOthers(ev, task, plan, check_options, deadline);
  if (others.proven_infeasible)
    return {std::nullopt, false, "the other tasks do not fit together even without " + taskName(o)};
  const Routes base = others.routes.value_or(Routes(ev.robotCount()));
  const Schedule base_plan = others.routes ? ev.schedule(base) : Schedule{};

  std::vector<TimeMs> grid = candidates(ev, task, {plan, &base_plan});
  if (grid.empty())
    return {std::nullopt, false, "no later start is on the candidate grid (nothing that holds it up ends later)"};
  const std::size_t total = grid.size();
  if (grid.size() > options.offer_candidates) grid.resize(options.offer_candidates);

  Problem trial = problem;
  const auto moved = [&](TimeMs start) {
    trial.tasks[task].window_start = start;
    trial.tasks[task].window_end = start + length;
    return RouteEvaluator(trial);
  };
  // A candidate that fits with `routes`, or the earlier time its robot reaches it there.
  const auto fits = [&](TimeMs start, const Routes& routes) {
    const auto earlier = reachedEarlier(moved(start), routes, task, o.window_start, start);
    if (earlier && moved(*earlier).totalCost(routes) != kInfeasibleCost) return *earlier;
    return start;
  };
  // 1. Inserted into the plan of the others, as a booking is placed.
  std::optional<std::size_t> inserted;
  Routes inserted_routes;
  for (std::size_t k = 0; others.routes && k < grid.size() && !deadline.expired(); ++k) {
    const RouteEvaluator trial_ev = moved(grid[k]);
    inserted_routes = base;
    if (insertMissing(trial_ev, inserted_routes, {task})) {
      inserted = k;
      break;
    }
  }
  // 2. The candidates before it, by the full check.
  bool proven = true;  // every candidate checked so far was proven infeasible
  std::size_t tried = 0;
  for (; tried < inserted.value_or(grid.size()); ++tried) {
    if (deadline.expired()) break;
    const Checked checked = check(moved(grid[tried]), base, check_options, deadline);
    if (checked.verdict == Verdict::Fits) return {fits(grid[tried], checked.routes), refusal_proven && proven};
    if (checked.verdict == Verdict::Unknown) proven = false;
  }
  const bool finished = tried == inserted.value_or(grid.size());
  if (inserted) return {fits(grid[*inserted], inserted_routes), refusal_proven && proven && finished};
  if (!finished || grid.size() < total) {
    return {std::nullopt, false,
            "no start found to fit within the search's budget (" + std::to_string(tried) + " of " +
                std::to_string(total) + " candidate starts tried" +
                (tried ? ", up to " + formatIso8601(grid[tried - 1]) : std::string()) + ")"};
  }
  return {std::nullopt, false,
          std::string(proven ? "no start on the candidate grid up to "
                             : "no start found to fit on the candidate grid up to ") +
              formatIso8601(grid.back()) + " fits"};
}

}  // namespace

bool insertMissing(const RouteEvaluator& ev, Routes& routes, std::vector<std::size_t> missing) {
  if (ev.totalCost(routes) == kInfeasibleCost) return false;
  // First tasks claim the front of their robots before the others are placed.
  std::stable_partition(missing.begin(), missing.end(), [&](std::size_t i) { return ev.problem().tasks[i].first; });
  std::vector<bool> done(ev.taskCount(), false);  // a pair's partner goes in with it
  for (std::size_t i : missing) {
    if (done[i]) continue;
    if (!insertCheapest(ev, routes, i)) return false;
    if (const auto partner = ev.partner(i)) done[*partner] = true;
  }
  return true;
}

std::optional<ExactOutcome> solveExactly(const RouteEvaluator& ev, bool any, const Deadline& deadline) {
  if (ev.robotCount() == 1 && ev.taskCount() <= kSingleRobotMaxTasks) {
    const auto exact = solveSingleRobot(ev, kInfeasibleCost, deadline);
    if (!exact) return std::nullopt;
    if (!*exact) return ExactOutcome{std::nullopt, "dp", true};
    return ExactOutcome{Routes{**exact}, "dp", true};
  }
  if (ev.taskCount() > kExactCheckTasks) return std::nullopt;
  auto outcome = exhaustive(ev, any, &deadline);
  if (!outcome.routes && !outcome.complete) return std::nullopt;
  return ExactOutcome{std::move(outcome.routes), "brute-force", outcome.complete && !any};
}

void offerStart(const Problem& problem, const Schedule* plan, const SolveOptions& options, Infeasible& out) {
  if (options.offer_budget <= std::chrono::milliseconds::zero() || options.offer_candidates == 0) return;
  std::optional<std::size_t> task;
  if (problem.new_task) task = findTask(problem, *problem.new_task);
  if (!task && !out.tasks.empty()) task = findTask(problem, out.tasks.front());
  if (!task) return;
  const auto began = SteadyClock::now();
  const RouteEvaluator ev(problem);
  const Offer offer = search(ev, *task, plan, out.proven, options, {began + options.offer_budget, options.stop});
  out.earliest_start = offer.start;
  out.earliest_proven = offer.start && offer.proven;
  out.no_offer = offer.start ? std::string() : offer.none;
  if (offer.start) {
    out.reason +=
        std::string(offer.proven ? "; the earliest start that fits is " : "; the earliest start found to fit is ") +
        formatIso8601(*offer.start);
  } else if (offer.say_none) {
    out.reason += "; " + offer.none;
  }
  out.elapsed_ms += std::chrono::duration<double, std::milli>(SteadyClock::now() - began).count();
}

}  // namespace detail

std::vector<TimeMs> offerCandidates(const Problem& problem, TaskId task, const Schedule* plan) {
  const auto index = findTask(problem, task);
  if (!index) return {};
  return detail::candidates(detail::RouteEvaluator(problem), *index, {plan});
}

}  // namespace cobot::scheduling
