// Scheduler core speed and quality on synthetic office-like problems: heuristic solve time
// against tasks and robots, the MIP against the heuristic on small sizes, one robot with 20
// tasks proven optimal, and one booking inserted at 200 open tasks and 10 robots.
// Run: build/benchmarks/scheduling_benchmark (figures in benchmarks/RESULTS.md).
#include "server/scheduling/checker.h"
#include "server/scheduling/random_problem.h"
#include "server/scheduling/solver.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace cobot::scheduling {
namespace {

// The first of a few seeds whose instance the heuristic can solve.
Problem feasible(std::size_t robots, std::size_t tasks) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    Problem p = randomProblem(sizedOfficeInstance(robots, tasks, seed));
    SolveOptions o;
    o.solver = SolverKind::Heuristic;
    o.max_iterations = 200;
    o.budget = std::chrono::seconds(10);
    if (std::holds_alternative<Solution>(solve(p, o))) return p;
  }
  throw std::runtime_error("no feasible instance in 50 seeds");
}

const Solution& mustSolve(const SolveResult& result) {
  if (!std::holds_alternative<Solution>(result)) throw std::runtime_error("benchmark instance not solved");
  return std::get<Solution>(result);
}

void BM_Heuristic(benchmark::State& state) {
  const auto robots = static_cast<std::size_t>(state.range(0));
  const auto tasks = static_cast<std::size_t>(state.range(1));
  const Problem p = feasible(robots, tasks);
  SolveOptions o;
  o.solver = SolverKind::Heuristic;
  o.max_iterations = static_cast<std::size_t>(state.range(2));
  o.budget = std::chrono::seconds(30);
  double objective = 0;
  for (auto _ : state) objective = mustSolve(solve(p, o)).objective;
  state.counters["objective"] = objective;
  state.counters["lns_iterations"] = static_cast<double>(state.range(2));
}
BENCHMARK(BM_Heuristic)
    ->ArgNames({"robots", "tasks", "iters"})
    ->Args({1, 10, 1000})
    ->Args({1, 20, 1000})
    ->Args({2, 20, 1000})
    ->Args({5, 50, 1000})
    ->Args({10, 100, 1000})
    ->Args({10, 200, 1000})
    ->Args({20, 500, 500})
    ->Args({50, 1000, 200})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The automatic solver on sizes the MIP takes: time to a proven optimum and its objective
// against the heuristic's (ratio 1 = the heuristic found the optimum).
constexpr int kInstances = 3;

// The first kInstances office-like instances of that size the heuristic can schedule.
std::vector<Problem> scheduledInstances(std::size_t robots, std::size_t tasks) {
  std::vector<Problem> problems;
  for (int k = 0; k < kInstances; ++k) {
    for (std::uint64_t seed = 1 + 100 * static_cast<std::uint64_t>(k);
         problems.size() < static_cast<std::size_t>(k + 1); ++seed) {
      Problem p = randomProblem(sizedOfficeInstance(robots, tasks, seed));
      SolveOptions h;
      h.solver = SolverKind::Heuristic;
      h.max_iterations = 200;
      if (std::holds_alternative<Solution>(solve(p, h))) problems.push_back(std::move(p));
    }
  }
  return problems;
}

void BM_MipVsHeuristic(benchmark::State& state) {
  const auto robots = static_cast<std::size_t>(state.range(0));
  const auto tasks = static_cast<std::size_t>(state.range(1));
  const std::vector<Problem> problems = scheduledInstances(robots, tasks);
  SolveOptions mip;
  mip.solver = SolverKind::Mip;
  mip.budget = std::chrono::seconds(10);
  SolveOptions heuristic;
  heuristic.solver = SolverKind::Heuristic;
  heuristic.max_iterations = 1000;
  int proven = 0;
  double ratio = 0, worst = 1, heuristic_ms = 0, slowest_ms = 0;
  for (auto _ : state) {
    proven = 0;
    ratio = 0;
    worst = 1;
    heuristic_ms = 0;
    slowest_ms = 0;
    for (const Problem& p : problems) {
      const Solution m = mustSolve(solve(p, mip));
      const Solution h = mustSolve(solve(p, heuristic));
      proven += m.proven_optimal ? 1 : 0;
      const double r = h.objective / std::max(m.objective, 1e-9);
      ratio += r / kInstances;
      worst = std::max(worst, r);
      heuristic_ms += h.elapsed_ms / kInstances;
      slowest_ms = std::max(slowest_ms, m.elapsed_ms);
    }
  }
  state.counters["proven_of_3"] = proven;
  state.counters["mip_max_ms"] = slowest_ms;
  state.counters["heur_ms"] = heuristic_ms;
  state.counters["heur/mip_mean"] = ratio;
  state.counters["heur/mip_worst"] = worst;
}
BENCHMARK(BM_MipVsHeuristic)
    ->ArgNames({"robots", "tasks"})
    ->Args({1, 10})
    ->Args({1, 15})
    ->Args({1, 20})
    ->Args({2, 8})
    ->Args({2, 10})
    ->Args({3, 8})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The one-robot dynamic program (what Auto runs for one robot) on the same instances as
// above: time to the proven optimum, and its objective against the MIP's where the MIP
// proves its own within its budget (ratio 1 = the same optimum).
void BM_OneRobotExact(benchmark::State& state) {
  const auto tasks = static_cast<std::size_t>(state.range(0));
  const std::vector<Problem> problems = scheduledInstances(1, tasks);
  SolveOptions dp, mip;
  dp.solver = SolverKind::Dp;
  dp.budget = std::chrono::seconds(10);
  mip.solver = SolverKind::Mip;
  mip.budget = std::chrono::seconds(10);
  int proven = 0, compared = 0;
  double slowest_ms = 0, mean_ms = 0, worst = 1;
  for (auto _ : state) {
    proven = compared = 0;
    slowest_ms = mean_ms = 0;
    worst = 1;
    for (const Problem& p : problems) {
      const Solution d = mustSolve(solve(p, dp));
      proven += d.proven_optimal ? 1 : 0;
      slowest_ms = std::max(slowest_ms, d.elapsed_ms);
      mean_ms += d.elapsed_ms / kInstances;
      if (tasks > 20) continue;  // the MIP needs more than its budget beyond
      const Solution m = mustSolve(solve(p, mip));
      if (!m.proven_optimal) continue;
      ++compared;
      worst = std::max(worst, std::max(d.objective, m.objective) / std::max(std::min(d.objective, m.objective), 1e-9));
    }
  }
  state.counters["proven_of_3"] = proven;
  state.counters["dp_max_ms"] = slowest_ms;
  state.counters["dp_mean_ms"] = mean_ms;
  state.counters["mip_proven_compared"] = compared;
  state.counters["dp_vs_mip_worst"] = worst;
}
BENCHMARK(BM_OneRobotExact)
    ->ArgNames({"tasks"})
    ->Args({10})
    ->Args({15})
    ->Args({20})
    ->Args({22})
    ->Args({24})
    ->Args({26})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// One booking into a solved schedule of 199 open tasks on 10 robots; each iteration inserts
// a different candidate task. Reports the latency distribution over iterations.
void BM_InsertBooking(benchmark::State& state) {
  const auto robots = static_cast<std::size_t>(state.range(0));
  const auto open = static_cast<std::size_t>(state.range(1));
  Problem p = feasible(robots, open + 40);
  std::vector<Task> candidates(p.tasks.end() - 40, p.tasks.end());
  p.tasks.resize(open - 1);
  SolveOptions o;
  o.solver = SolverKind::Heuristic;
  o.max_iterations = 500;
  o.budget = std::chrono::seconds(30);
  const Schedule current = mustSolve(solve(p, o)).schedule;
  std::vector<double> ms;
  std::size_t k = 0, inserted = 0;
  SolveOptions fast;
  fast.budget = std::chrono::milliseconds(20);
  for (auto _ : state) {
    Problem with = p;
    with.tasks.push_back(candidates[k++ % candidates.size()]);
    const auto t0 = std::chrono::steady_clock::now();
    const SolveResult r = insertTask(with, current, with.tasks.back().id, fast);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (const auto* s = std::get_if<Solution>(&r)) {
      if (!checkSchedule(with, s->schedule).empty()) throw std::runtime_error("invalid insertion");
      ++inserted;
    }
    benchmark::DoNotOptimize(r);
  }
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) {
    return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * static_cast<double>(ms.size())))];
  };
  state.counters["p50_ms"] = at(0.5);
  state.counters["p99_ms"] = at(0.99);
  state.counters["max_ms"] = ms.back();
  state.counters["inserted_share"] = static_cast<double>(inserted) / static_cast<double>(ms.size());
}
BENCHMARK(BM_InsertBooking)
    ->ArgNames({"robots", "open"})
    ->Args({10, 200})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(200);

}  // namespace
}  // namespace cobot::scheduling

BENCHMARK_MAIN();
