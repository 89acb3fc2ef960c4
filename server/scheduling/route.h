// Internal to the scheduling core: routes as task indices per robot, and their evaluation.
// With a fixed order, starting each task as early as possible is optimal for every
// Objective (all weights are non-negative), so evaluating a route is one linear pass; the
// pass also follows the load (demands against the robot's capacity) and checks that each
// pickup-and-delivery pair is complete on the route with its pickup first.
#pragma once

#include "server/scheduling/problem.h"

#include <cstddef>
#include <cstdint>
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
  // The other task of the task's pickup-and-delivery pair, if it has one.
  std::optional<std::size_t> partner(std::size_t task) const { return partner_[task]; }
  bool isPickup(std::size_t task) const { return partner_[task] && is_pickup_[task]; }
  bool hasPairs() const { return !problem_.pairs.empty(); }
  // When the robot is free to start: max(available_at, now).
  TimeMs freeAt(std::size_t robot) const;

  // Cost of the route on that robot, or kInfeasibleCost.
  double cost(std::size_t robot, std::span<const std::size_t> route) const;
  // Whether the route can begin that way: feasible but for pickups whose deliveries are
  // still to come. Appending tasks never repairs a prefix this rejects.
  bool feasiblePrefix(std::size_t robot, std::span<const std::size_t> route) const;
  // The same with `task` inserted before position `pos` (pos == route.size(): appended).
  double costWithInsert(std::size_t robot, std::span<const std::size_t> route, std::size_t pos,
                        std::size_t task) const;
  // The same with a pair inserted: `pickup` before position `pickup_pos`, `delivery` before
  // `delivery_pos` (positions in `route`, pickup_pos <= delivery_pos; the pickup comes first).
  // If infeasible, `failed_at` (if given) gets the position in the new route where the pass
  // failed (its length: at the return to the end location).
  double costWithInsertPair(std::size_t robot, std::span<const std::size_t> route, std::size_t pickup_pos,
                            std::size_t pickup, std::size_t delivery_pos, std::size_t delivery,
                            std::size_t* failed_at = nullptr) const;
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
  struct WalkOptions {
    std::vector<PlannedTask>* out = nullptr;  // planned times, if wanted
    bool prefix = false;                      // pickups may stay open at the end
    std::size_t* failed_at = nullptr;         // where an infeasible pass failed
  };
  template <typename At>
  double walk(std::size_t robot, std::size_t n, At at, const WalkOptions& options) const;

  const Problem& problem_;
  std::vector<std::optional<std::size_t>> pinned_;
  std::vector<std::optional<std::size_t>> partner_;
  std::vector<bool> is_pickup_;
  // Which pickups a walk has passed, stamped with the walk's number (so no clearing); this is
  // why an evaluator serves one thread at a time.
  mutable std::vector<std::uint64_t> seen_at_;
  mutable std::uint64_t walks_ = 0;
};

}  // namespace cobot::scheduling::detail
