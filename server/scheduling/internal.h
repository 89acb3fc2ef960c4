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
  bool expired() const { return SteadyClock::now() >= at || (stop && stop->load(std::memory_order_relaxed)); }
  double remainingSeconds() const { return std::chrono::duration<double>(at - SteadyClock::now()).count(); }
};

struct HeuristicResult {
  Routes routes;
  std::vector<std::size_t> unassigned;  // tasks it could not place
  double cost = 0.0;                    // of `routes`
};

// Insertion (starting from `start` if given: its infeasible parts are re-inserted), local
// search, then ruin-and-recreate until the deadline, the iteration cap or convergence.
HeuristicResult runHeuristic(const RouteEvaluator& evaluator, const SolveOptions& options, const Deadline& deadline,
                             const Routes* start);

// Cheapest feasible insertion of `task` into `routes`; false if it fits nowhere.
bool insertCheapest(const RouteEvaluator& evaluator, Routes& routes, std::size_t task);

// Inserts each of `missing` at its cheapest feasible place, first tasks first (a pair's partner
// goes in with it); false if `routes` is infeasible to begin with or one of them fits nowhere.
bool insertMissing(const RouteEvaluator& evaluator, Routes& routes, std::vector<std::size_t> missing);

// Proven infeasibility found without search: a task that cannot fit even alone, or (on a
// robot all of them must use) two tasks neither order of which fits.
std::optional<Infeasible> precheck(const RouteEvaluator& evaluator);

// Why `unassigned` did not fit beside `routes`: the offending task (Problem::new_task if it
// is among them) and the tasks planned in its way.
Infeasible explain(const RouteEvaluator& evaluator, const Routes& routes, const std::vector<std::size_t>& unassigned);

inline std::string taskName(const Task& task) {
  return task.name.empty() ? "task " + std::to_string(task.id) : task.name;
}

// The offer of an infeasible answer (offer.cc): searches a later start for its offending task
// (Problem::new_task if set, else out.tasks' first) from `plan` (the schedule the solve started
// from, if any) within options.offer_budget, and fills out.earliest_start and earliest_proven,
// or no_offer, saying so at the end of out.reason; its time counts into out.elapsed_ms.
void offerStart(const Problem& problem, const Schedule* plan, const SolveOptions& options, Infeasible& out);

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

// Exhaustive search over every assignment and order; nullopt: infeasible. Tiny sizes only.
inline constexpr std::size_t kBruteForceMaxTasks = 8;
std::optional<Routes> bruteForce(const RouteEvaluator& evaluator);
// The brute-force solver's limit on robots: 8 tasks on 4 robots are already millions of orders.
inline constexpr std::size_t kBruteForceMaxRobots = 4;
// The same, stopping at the first feasible schedule if `any`, and at the deadline if given
// (then `complete` is false and an empty `routes` proves nothing).
struct ExhaustiveOutcome {
  std::optional<Routes> routes;
  bool complete = true;
};
ExhaustiveOutcome exhaustive(const RouteEvaluator& evaluator, bool any, const Deadline* deadline);

// The exact searches where they are quick: the dynamic program for one robot, the exhaustive
// search for several robots up to kExactCheckTasks tasks (the first schedule found if `any`,
// else the optimum). nullopt: too large, or given up at the deadline before anything was found;
// no routes: proven infeasible.
inline constexpr std::size_t kExactCheckTasks = kBruteForceMaxTasks;
struct ExactOutcome {
  std::optional<Routes> routes;
  std::string solver;    // "dp", "brute-force"
  bool optimal = false;  // routes are an optimum
};
std::optional<ExactOutcome> solveExactly(const RouteEvaluator& evaluator, bool any, const Deadline& deadline);

}  // namespace cobot::scheduling::detail
