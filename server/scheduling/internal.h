// Internal to the scheduling core: the engines behind the Solver interface, in terms of
// routes of task indices (route.h). Not for use outside server/scheduling/.
#pragma once

#include "server/scheduling/route.h"
#include "server/scheduling/solver.h"

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace cobot::scheduling::detail {

using SteadyClock = std::chrono::steady_clock;

struct Deadline {
  SteadyClock::time_point at;
  const std::atomic<bool>* stop = nullptr;
  bool expired() const {
    return SteadyClock::now() >= at || (stop && stop->load(std::memory_order_relaxed));
  }
  double remainingSeconds() const {
    return std::chrono::duration<double>(at - SteadyClock::now()).count();
  }
};

struct HeuristicResult {
  Routes routes;
  std::vector<std::size_t> unassigned;  // tasks it could not place
  double cost = 0.0;                    // of `routes`
};

// Insertion (starting from `start` if given: its infeasible parts are re-inserted), local
// search, then ruin-and-recreate until the deadline, the iteration cap or convergence.
HeuristicResult runHeuristic(const RouteEvaluator& evaluator, const SolveOptions& options,
                             const Deadline& deadline, const Routes* start);

// Cheapest feasible insertion of `task` into `routes`; false if it fits nowhere.
bool insertCheapest(const RouteEvaluator& evaluator, Routes& routes, std::size_t task);

// Proven infeasibility found without search: a task that cannot fit even alone, or (on a
// robot all of them must use) two tasks neither order of which fits.
std::optional<Infeasible> precheck(const RouteEvaluator& evaluator);

// Why `unassigned` did not fit beside `routes`: the offending task (Problem::new_task if it
// is among them), the tasks planned in its way, and the earliest window start that fits.
Infeasible explain(const RouteEvaluator& evaluator, const Routes& routes,
                   const std::vector<std::size_t>& unassigned);

struct MipOutcome {
  std::optional<Routes> routes;  // best found
  bool proven_optimal = false;
  bool proven_infeasible = false;
  std::optional<double> bound;  // lower bound on the objective
};
// Empty if the MIP models this problem; else why not.
std::optional<std::string> mipUnsupported(const Problem& problem);
MipOutcome solveMip(const RouteEvaluator& evaluator, const Routes* warm_start, const Deadline& deadline);

// Exact search for a one-robot problem (dynamic_program.cc): dynamic programming over the
// subsets of tasks done, cut by `incumbent` (the cost of a known schedule, or kInfeasibleCost).
// Returns nullopt when it gave up (the deadline, more than max_labels labels, too many tasks);
// else the optimal route if one costs less than the incumbent, or an empty optional, which
// proves that none does (the incumbent is optimal; without one, the problem is infeasible).
inline constexpr std::size_t kSingleRobotMaxTasks = 26;
std::optional<std::optional<Route>> solveSingleRobot(const RouteEvaluator& evaluator, double incumbent,
                                                     const Deadline& deadline, std::size_t max_labels = 4'000'000);

// Exhaustive search over every assignment and order, for tiny sizes only (at most
// kBruteForceMaxTasks tasks and kBruteForceMaxRobots robots; more throws invalid_argument: 8
// tasks on 4 robots are already millions of orders). It stops at the deadline (or the stop
// flag): `complete` says whether it saw everything, so whether `best` is optimal, or the lack
// of one proves the problem infeasible.
inline constexpr std::size_t kBruteForceMaxTasks = 8;
inline constexpr std::size_t kBruteForceMaxRobots = 4;
struct BruteForceResult {
  std::optional<Routes> best;
  bool complete = false;
};
BruteForceResult bruteForce(const RouteEvaluator& evaluator, const Deadline& deadline);

}  // namespace cobot::scheduling::detail
