// The scheduler's solvers behind one interface: a heuristic (cheapest insertion, local
// search, ruin-and-recreate under a time budget with a fixed seed), an exact MIP (CBC,
// warm-started from the heuristic, bounded by a deadline of its own), an exact dynamic
// program for one robot, a brute force for tiny instances (tests: at most 8 tasks on 4 robots,
// within its budget like every solver), and an automatic choice by
// size and budget. Also the booking fast path:
// insert one new task into the current schedule.
#pragma once

#include "server/scheduling/problem.h"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

namespace cobot::scheduling {

// Dp: the exact one-robot search (dynamic programming over subsets of tasks), proven optimal
// within seconds where the MIP needs many (SCHEDULING.md); Auto takes it for one robot.
enum class SolverKind { Auto, Heuristic, Mip, BruteForce, Dp };
std::string_view toString(SolverKind kind);  // "auto", "heuristic", "mip", "brute-force", "dp"
std::optional<SolverKind> parseSolverKind(std::string_view text);

struct SolveOptions {
  SolverKind solver = SolverKind::Auto;
  // Wall-clock budget of the whole solve (measured with steady_clock).
  std::chrono::milliseconds budget{1000};
  std::uint64_t seed = 1;
  // Caps the heuristic's ruin-and-recreate iterations; with a cap (and a budget it does not
  // reach) a run repeats exactly on any machine.
  std::optional<std::size_t> max_iterations;
  // Set from another thread to stop early with the best found so far.
  const std::atomic<bool>* stop = nullptr;
  // The current plan: the heuristic starts from it, so a re-solve keeps what need not change.
  std::optional<Schedule> previous;
  // When the answer is infeasible, the search for a later start that fits (Infeasible::
  // earliest_start) tries at most this many candidate starts within this much time (on top of
  // `budget`); a zero budget makes no offer.
  std::chrono::milliseconds offer_budget{250};
  std::size_t offer_candidates = 64;
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string_view name() const = 0;
  virtual SolveResult solve(const Problem& problem, const SolveOptions& options) const = 0;
};

std::unique_ptr<Solver> makeSolver(SolverKind kind);

// Validates, then solves with options.solver. An infeasible answer comes with an offer (see
// offerCandidates()), searched from options.previous.
SolveResult solve(const Problem& problem, const SolveOptions& options = {});

// The booking fast path: `current` plans every task of `problem` but the new one(s) (unknown
// ids in it are dropped). Tries the cheapest feasible insertion with the current orders kept;
// if none fits, re-solves with the heuristic under options.budget, and where that fails on a
// small problem (one robot, or up to 8 tasks) decides by the exact search; if no schedule is
// found, returns Infeasible naming the task, the tasks in its way and an offer searched from
// `current`.
SolveResult insertTask(const Problem& problem, const Schedule& current, TaskId new_task,
                       const SolveOptions& options = {});

// The window starts an infeasible answer's offer for `task` is searched on, earliest first,
// all later than the task's own window start: the times a robot could begin it, as its free
// time plus the travel to the task, and, for every other task, its earliest possible end, its
// window's end and its end in `plan` (if it is planned there), each plus the travel from it.
// A window moved to such a time begins when the robot can, so it keeps its slack. The search
// checks them in this order (with the planned ends of the plan of the others it starts from
// added) and offers the first that fits.
std::vector<TimeMs> offerCandidates(const Problem& problem, TaskId task, const Schedule* plan = nullptr);

}  // namespace cobot::scheduling
