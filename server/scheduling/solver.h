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
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string_view name() const = 0;
  virtual SolveResult solve(const Problem& problem, const SolveOptions& options) const = 0;
};

std::unique_ptr<Solver> makeSolver(SolverKind kind);

// Validates, then solves with options.solver.
SolveResult solve(const Problem& problem, const SolveOptions& options = {});

// The booking fast path: `current` plans every task of `problem` but the new one(s) (unknown
// ids in it are dropped). Tries the cheapest feasible insertion with the current orders kept;
// if none fits, re-solves with the heuristic under options.budget; if that fails too, returns
// Infeasible naming the task, the tasks in its way and the earliest window start that fits.
SolveResult insertTask(const Problem& problem, const Schedule& current, TaskId new_task,
                       const SolveOptions& options = {});

}  // namespace cobot::scheduling
