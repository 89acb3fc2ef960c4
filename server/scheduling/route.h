// Internal to the scheduling core: routes as task indices per robot, and their evaluation.
// With a fixed order, starting each task as early as possible is optimal for every
// Objective (all weights are non-negative), so evaluating a route is one linear pass; the
// pass also follows the load (demands against the robot's capacity) and checks that each
// pickup-and-delivery pair is complete on the route with its pickup first.
// A RouteProfile keeps what such a pass finds along a feasible route (times, loads, prefix
// costs, forward time slack in the manner of Savelsbergh), so that inserting a task or a pair
// into it is evaluated without walking the route again.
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

// What the pass over one route leaves behind; built by RouteEvaluator::profile, valid until
// the route changes. If the route is infeasible, insertions into it are evaluated by a full
// pass.
struct RouteProfile {
  // State before task k of the route (k = route length: after the last task), and the
  // cached times of task k (k < route length).
  struct Node {
    TimeMs depart = 0;      // when the robot is free before task k
    Location here = 0;      // where it is then
    std::int64_t load = 0;  // the load then (demands of tasks 0..k-1)
    double delay = 0.0;     // the pass's delay and travel sums then
    double travel = 0.0;
    TimeMs arrival = 0;  // at task k's entry
    TimeMs start = 0;
    TimeMs slack = 0;   // how much later task k may start (its window)
    TimeMs waited = 0;  // waiting before tasks 0..k-1 (start - arrival), summed
    // min over j >= k of (slack_j + waited_{j+1}), and the end's slack + waited_L: an arrival
    // at task k later by d is feasible iff d <= slack_min - waited (forward time slack).
    TimeMs slack_min = 0;
    std::int64_t load_min = 0;  // min / max of the load after each task j >= k
    std::int64_t load_max = 0;
    double priority_sum = 0.0;     // sum over j < k of priority_j
    double priority_waited = 0.0;  // sum over j < k of priority_j * waited_{j+1}
  };
  std::size_t robot = 0;
  bool feasible = false;
  double cost = kInfeasibleCost;
  double delay = 0.0;  // the route's delay and travel sums
  double travel = 0.0;
  std::vector<Node> nodes;  // route length + 1
};

class RouteEvaluator {
 public:
  explicit RouteEvaluator(const Problem& problem);

  const Problem& problem() const { return problem_; }
  std::size_t robotCount() const { return problem_.robots.size(); }
  std::size_t taskCount() const { return problem_.tasks.size(); }

  // Robot index a task is pinned to, if any.
  std::optional<std::size_t> pinnedRobot(std::size_t task) const { return pinned_[task]; }
  bool allowed(std::size_t task, std::size_t robot) const { return !pinned_[task] || *pinned_[task] == robot; }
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
  // The same with `task` inserted before position `pos` (pos == route.size(): appended), by a
  // full pass.
  double costWithInsert(std::size_t robot, std::span<const std::size_t> route, std::size_t pos, std::size_t task) const;
  // The same with a pair inserted: `pickup` before position `pickup_pos`, `delivery` before
  // `delivery_pos` (positions in `route`, pickup_pos <= delivery_pos; the pickup comes first).
  // If infeasible, `failed_at` (if given) gets the position in the new route where the pass
  // failed (its length: at the return to the end location).
  double costWithInsertPair(std::size_t robot, std::span<const std::size_t> route, std::size_t pickup_pos,
                            std::size_t pickup, std::size_t delivery_pos, std::size_t delivery,
                            std::size_t* failed_at = nullptr) const;

  // The pass over the route, kept in `out` (its storage reused).
  void profile(std::size_t robot, std::span<const std::size_t> route, RouteProfile& out) const;
  // The two above from the route's profile: O(1) for a task when the delay weight is zero
  // or the insertion delays what follows (O(log length) for the delay then), O(tasks moved
  // earlier) otherwise; a pair adds the tasks between pickup and delivery. Same feasibility
  // and cost as the full pass (the delay summed in another order: equal for whole-numbered
  // priorities). `failed_at` as above where the pass fails at or before the delivery; past
  // it, the new route's length.
  double costWithInsert(const RouteProfile& profile, std::span<const std::size_t> route, std::size_t pos,
                        std::size_t task) const;
  double costWithInsertPair(const RouteProfile& profile, std::span<const std::size_t> route, std::size_t pickup_pos,
                            std::size_t pickup, std::size_t delivery_pos, std::size_t delivery,
                            std::size_t* failed_at = nullptr) const;
  // Planned times of a feasible route (empty optional if infeasible).
  std::optional<std::vector<PlannedTask>> times(std::size_t robot, std::span<const std::size_t> route) const;

  double totalCost(const Routes& routes) const;   // kInfeasibleCost if any route is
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
    RouteProfile* profile = nullptr;          // the pass's states, if wanted
  };
  template <typename At>
  double walk(std::size_t robot, std::size_t n, At at, const WalkOptions& options) const;
  double combine(double delay, double travel, bool used) const;
  struct Pass;
  // The rest of a profiled route from task `from` on, unchanged in order, after inserted
  // tasks left the robot free at `t` at `here` with the load changed by `load_change`.
  double finishFrom(const RouteProfile& profile, std::span<const std::size_t> route, std::size_t from, TimeMs t,
                    Location here, std::int64_t load_change, double delay, double travel) const;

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
