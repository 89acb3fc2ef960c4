// Internal to the scheduling core: routes as task indices per robot, and their evaluation.
// With a fixed order, starting each task as early as possible is optimal for every
// Objective (all weights are non-negative), so evaluating a route is one linear pass.
#pragma once

#include "server/scheduling/problem.h"

#include <cstddef>
#include <span>
#include <vector>

namespace cobot::scheduling::detail {

using Route = std::vector<std::size_t>;  // task indices in execution order
using Routes = std::vector<Route>;       // one per robot, in Problem::robots order

inline constexpr double kInfeasibleCost = std::numeric_limits<double>::infinity();

class RouteEvaluator {
 public:
  explicit RouteEvaluator(const Problem& problem);

  const Problem& problem() const { return problem_; }
  std::size_t robotCount() const { return problem_.robots.size(); }
  std::size_t taskCount() const { return problem_.tasks.size(); }

  // Robot index a task is pinned to, if any.
  std::optional<std::size_t> pinnedRobot(std::size_t task) const { return pinned_[task]; }
  bool allowed(std::size_t task, std::size_t robot) const {
    return !pinned_[task] || *pinned_[task] == robot;
  }
  // When the robot is free to start: max(available_at, now).
  TimeMs freeAt(std::size_t robot) const;

  // Cost of the route on that robot, or kInfeasibleCost.
  double cost(std::size_t robot, std::span<const std::size_t> route) const;
  // The same with `task` inserted before position `pos` (pos == route.size(): appended).
  double costWithInsert(std::size_t robot, std::span<const std::size_t> route, std::size_t pos,
                        std::size_t task) const;
  // Planned times of a feasible route (empty optional if infeasible).
  std::optional<std::vector<PlannedTask>> times(std::size_t robot,
                                                std::span<const std::size_t> route) const;

  double totalCost(const Routes& routes) const;  // kInfeasibleCost if any route is
  Schedule schedule(const Routes& routes) const;  // routes must be feasible
  // Routes of a schedule's task ids (unknown ids dropped); tasks it misses are appended to
  // `missing`.
  Routes routesOf(const Schedule& schedule, std::vector<std::size_t>& missing) const;

  // Travel with kNoPath propagated.
  TimeMs travel(Location from, Location to) const { return problem_.travel(from, to); }

 private:
  template <typename At>
  double walk(std::size_t robot, std::size_t n, At at, std::vector<PlannedTask>* out) const;

  const Problem& problem_;
  std::vector<std::optional<std::size_t>> pinned_;
};

}  // namespace cobot::scheduling::detail
