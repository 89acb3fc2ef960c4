// The route evaluator's insertion from a route profile (cached times, loads and forward slack)
// against the full pass over the new route, on many random problems: capacities, pairs,
// pinned and first tasks, robots busy until later and ending at a depot, asymmetric matrices
// with missing paths and without the triangle inequality, every objective weight.
#include "server/scheduling/route.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace cobot::scheduling::detail {
namespace {

struct Generator {
  std::mt19937_64 rng;
  explicit Generator(std::uint64_t seed) : rng(seed) {}
  std::int64_t between(std::int64_t lo, std::int64_t hi) {
    return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng);
  }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng); }

  Problem problem(bool whole_priorities) {
    Problem p;
    p.now = between(0, 30);
    const auto places = static_cast<std::size_t>(between(2, 7));
    p.travel.ms.assign(places, std::vector<TimeMs>(places, 0));
    for (std::size_t i = 0; i < places; ++i) {
      for (std::size_t j = 0; j < places; ++j) {
        if (i != j) p.travel.ms[i][j] = chance(0.05) ? kNoPath : between(0, 60);
      }
    }
    const auto robots = static_cast<std::size_t>(between(1, 3));
    for (std::size_t r = 0; r < robots; ++r) {
      Robot robot;
      robot.id = "r" + std::to_string(r);
      robot.location = static_cast<Location>(between(0, static_cast<std::int64_t>(places) - 1));
      robot.available_at = between(0, 60);
      if (chance(0.5)) {
        robot.end_location = static_cast<Location>(between(0, static_cast<std::int64_t>(places) - 1));
        robot.end_by = chance(0.3) ? std::numeric_limits<TimeMs>::max() : between(150, 600);
      }
      if (chance(0.6)) robot.capacity = between(0, 4);
      p.robots.push_back(robot);
    }
    const auto tasks = static_cast<std::size_t>(between(1, 12));
    std::vector<bool> robot_has_first(robots, false);
    for (std::size_t i = 0; i < tasks; ++i) {
      Task task;
      task.id = static_cast<TaskId>(i + 1);
      task.entry = static_cast<Location>(between(0, static_cast<std::int64_t>(places) - 1));
      task.exit = chance(0.5) ? task.entry : static_cast<Location>(between(0, static_cast<std::int64_t>(places) - 1));
      task.duration = between(0, 25);
      task.window_start = between(0, 250);
      task.window_end =
          chance(0.1) ? std::numeric_limits<TimeMs>::max() / 2 : task.window_start + task.duration + between(0, 300);
      task.priority = whole_priorities ? static_cast<double>(between(0, 3)) : 0.1 * static_cast<double>(between(0, 30));
      task.demand = chance(0.5) ? between(-2, 2) : 0;
      if (chance(0.15)) {
        const auto r = static_cast<std::size_t>(between(0, static_cast<std::int64_t>(robots) - 1));
        task.robot = p.robots[r].id;
        if (!robot_has_first[r] && chance(0.4)) {
          task.first = true;
          robot_has_first[r] = true;
        }
      }
      p.tasks.push_back(task);
    }
    // Pairs of unpinned, non-first tasks, the pickup loading what the delivery unloads.
    for (std::size_t i = 0; i + 1 < tasks; i += 2) {
      Task& a = p.tasks[i];
      Task& b = p.tasks[i + 1];
      if (a.robot || b.robot || !chance(0.5)) continue;
      a.demand = between(0, 2);
      b.demand = chance(0.8) ? -a.demand : between(-2, 0);
      p.pairs.push_back({a.id, b.id});
    }
    const double delays[] = {0.0, 1.0, 0.5};
    const double travels[] = {0.0, 1.0, 0.001};
    const double vehicles[] = {0.0, 100.0};
    p.objective = {delays[between(0, 2)], travels[between(0, 2)], vehicles[between(0, 1)]};
    return p;
  }

  // A route grown by random insertions that keep it feasible (pairs together), or, now and
  // then, any order of random tasks.
  Route route(const RouteEvaluator& ev, std::size_t robot, const std::vector<bool>& used) {
    Route route;
    const std::size_t n = ev.taskCount();
    if (chance(0.2)) {
      for (std::size_t i = 0; i < n; ++i) {
        if (!used[i] && chance(0.4))
          route.insert(route.begin() + between(0, static_cast<std::int64_t>(route.size())), i);
      }
      return route;
    }
    for (int attempt = 0; attempt < 30; ++attempt) {
      const auto task = static_cast<std::size_t>(between(0, static_cast<std::int64_t>(n) - 1));
      if (used[task] || std::find(route.begin(), route.end(), task) != route.end()) continue;
      Route next = route;
      const auto partner = ev.partner(task);
      if (partner && (used[*partner] || std::find(route.begin(), route.end(), *partner) != route.end())) continue;
      const std::size_t pickup = partner && !ev.isPickup(task) ? *partner : task;
      const auto at = between(0, static_cast<std::int64_t>(next.size()));
      next.insert(next.begin() + at, pickup);
      if (partner) {
        const std::size_t delivery = pickup == task ? *partner : task;
        next.insert(next.begin() + between(at + 1, static_cast<std::int64_t>(next.size())), delivery);
      }
      if (ev.cost(robot, next) != kInfeasibleCost) route = std::move(next);
    }
    return route;
  }
};

bool sameCost(double fast, double full, bool exact) {
  if (fast == kInfeasibleCost || full == kInfeasibleCost) return fast == full;
  if (exact) return fast == full;
  return std::abs(fast - full) <= 1e-9 * std::max(1.0, std::abs(full));
}

struct Counts {
  std::size_t single = 0, single_feasible = 0, pair = 0, pair_feasible = 0, infeasible_routes = 0;
};

void compareOn(const Problem& problem, Generator& gen, bool exact, Counts& counts) {
  const RouteEvaluator ev(problem);
  RouteProfile profile;
  for (int sample = 0; sample < 4; ++sample) {
    std::vector<bool> used(ev.taskCount(), false);
    for (std::size_t robot = 0; robot < ev.robotCount(); ++robot) {
      const Route route = gen.route(ev, robot, used);
      for (std::size_t task : route) used[task] = true;
      ev.profile(robot, route, profile);
      const double cost = ev.cost(robot, route);
      ASSERT_EQ(profile.feasible, cost != kInfeasibleCost);
      if (profile.feasible) {
        ASSERT_EQ(profile.cost, cost);
      }
      counts.infeasible_routes += profile.feasible ? 0 : 1;
      for (std::size_t task = 0; task < ev.taskCount(); ++task) {
        if (std::find(route.begin(), route.end(), task) != route.end()) continue;
        for (std::size_t pos = 0; pos <= route.size(); ++pos) {
          const double full = ev.costWithInsert(robot, route, pos, task);
          const double fast = ev.costWithInsert(profile, route, pos, task);
          ASSERT_TRUE(sameCost(fast, full, exact))
              << "task " << task << " at " << pos << ": " << fast << " vs " << full;
          ++counts.single;
          counts.single_feasible += full != kInfeasibleCost ? 1 : 0;
        }
        const auto partner = ev.partner(task);
        if (!ev.isPickup(task) || std::find(route.begin(), route.end(), *partner) != route.end()) continue;
        for (std::size_t pos = 0; pos <= route.size(); ++pos) {
          for (std::size_t dpos = pos; dpos <= route.size(); ++dpos) {
            std::size_t full_at = 0, fast_at = 0;
            const double full = ev.costWithInsertPair(robot, route, pos, task, dpos, *partner, &full_at);
            const double fast = ev.costWithInsertPair(profile, route, pos, task, dpos, *partner, &fast_at);
            ASSERT_TRUE(sameCost(fast, full, exact))
                << "pair " << task << " at " << pos << ", " << dpos << ": " << fast << " vs " << full;
            if (full == kInfeasibleCost) {
              // Where it failed, exactly up to the delivery; past it, only that it was past it.
              if (full_at <= dpos + 1) {
                ASSERT_EQ(fast_at, full_at) << "pair " << task << " at " << pos << ", " << dpos;
              } else {
                ASSERT_GT(fast_at, dpos + 1) << "pair " << task << " at " << pos << ", " << dpos;
              }
            }
            ++counts.pair;
            counts.pair_feasible += full != kInfeasibleCost ? 1 : 0;
          }
        }
      }
    }
  }
}

TEST(RouteProfileTest, InsertionFromTheProfileMatchesTheFullPassWithWholePriorities) {
  Generator gen(7);
  Counts counts;
  for (int i = 0; i < 3000; ++i) {
    compareOn(gen.problem(true), gen, true, counts);
    if (HasFatalFailure()) return;
  }
  // The random problems reach every branch often: feasible and infeasible insertions of both
  // kinds, and routes the profile cannot serve.
  EXPECT_GT(counts.single_feasible, 10000u);
  EXPECT_GT(counts.single - counts.single_feasible, 10000u);
  EXPECT_GT(counts.pair_feasible, 2000u);
  EXPECT_GT(counts.pair - counts.pair_feasible, 2000u);
  EXPECT_GT(counts.infeasible_routes, 500u);
}

TEST(RouteProfileTest, InsertionFromTheProfileMatchesTheFullPassWithFractionalPriorities) {
  Generator gen(11);
  Counts counts;
  for (int i = 0; i < 1000; ++i) {
    compareOn(gen.problem(false), gen, false, counts);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(counts.single_feasible, 3000u);
}

}  // namespace
}  // namespace cobot::scheduling::detail
