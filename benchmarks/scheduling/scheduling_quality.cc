// Scheduler quality (issue 7). (1) The public Solomon VRPTW and Li & Lim PDPTW instances with
// their own objective (vehicles, then real-valued Euclidean distance) against the best-known
// values; the Li & Lim best-known solutions are first checked against our model. (2) Small
// instances against a proven optimum: the first 8 customers (or 4 pickup-and-delivery pairs)
// of each public instance by brute force, and office-like problems with the CoBot objective
// against CBC. (3) Office-like problems with the CoBot objective: a short answer against a
// long one. Every schedule goes through the checker. Writes gap_per_instance.svg.
// Run: build/benchmarks/scheduling_quality [--budget-s 30] [--only c101] [--out DIR]
#include "benchmarks/scheduling/instances.h"
#include "benchmarks/scheduling/svg_chart.h"
#include "server/scheduling/checker.h"
#include "server/scheduling/random_problem.h"
#include "server/scheduling/solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace cobot::scheduling::bench {
namespace {

const char* const kSolomon[] = {"c101", "c102", "c201", "r101", "r102", "r201", "rc101", "rc102", "rc201"};
const char* const kLiLim[] = {"lc101", "lr101", "lrc101", "lc201", "lr201", "lrc201"};

struct Args {
  double budget_s = 30;
  std::string only;
  std::string out = ".";
};

const Solution* solutionOf(const SolveResult& r) { return std::get_if<Solution>(&r); }

std::string describe(const SolveResult& r) {
  if (const auto* i = std::get_if<Infeasible>(&r)) return std::string("infeasible: ").append(i->reason);
  if (const auto* v = std::get_if<Invalid>(&r)) return std::string("invalid: ").append(v->message());
  return "solved";
}

SolveOptions heuristic(double budget_s, std::uint64_t seed = 1) {
  SolveOptions o;
  o.solver = SolverKind::Heuristic;
  o.budget = std::chrono::milliseconds(static_cast<long>(budget_s * 1000));
  o.seed = seed;
  return o;
}

// The first `tasks` customers of an instance (whole pairs for Li & Lim), on three vehicles.
Instance prefix(const Instance& full, std::size_t tasks) {
  Instance out = full;
  Problem& p = out.problem;
  std::vector<TaskId> keep;
  if (p.pairs.empty()) {
    for (std::size_t i = 0; i < tasks; ++i) keep.push_back(p.tasks[i].id);
  } else {
    p.pairs.resize(tasks / 2);
    for (const PickupDelivery& pair : p.pairs) keep.insert(keep.end(), {pair.pickup, pair.delivery});
  }
  std::erase_if(p.tasks, [&](const Task& t) { return std::find(keep.begin(), keep.end(), t.id) == keep.end(); });
  p.robots.resize(3);
  return out;
}

struct PublicRow {
  std::string name;
  int vehicles = 0, bks_vehicles = 0;
  double distance = 0, bks_distance = 0, seconds = 0;
};

std::vector<PublicRow> publicInstances(const Args& args) {
  std::vector<PublicRow> rows;
  const auto dir = dataDir();
  std::printf("== public instances (budget %.0f s each, heuristic, vehicles then distance) from %s\n", args.budget_s,
              dir.string().c_str());
  std::printf("%-8s %-9s %6s %10s | %6s %10s | %8s %7s %6s\n", "instance", "family", "veh", "distance", "bk veh",
              "bk dist", "gap %", "time s", "check");
  auto run = [&](const std::optional<Instance>& loaded, const char* name) {
    if (!args.only.empty() && args.only != name) return;
    if (!loaded) {
      std::printf("%-8s skipped: files absent\n", name);
      return;
    }
    const Instance& inst = *loaded;
    if (!inst.bks_routes.empty()) {
      // The published best solution must pass our checker with the published length.
      const auto timed = timeRoutes(inst, inst.bks_routes);
      const auto violations = timed ? checkSchedule(inst.problem, *timed) : std::vector<std::string>{"cannot time"};
      const RouteTotals t = timed ? totals(inst, *timed) : RouteTotals{};
      std::printf(
          "%-8s best-known solution: %d routes, %.4f, %s\n", name, t.vehicles, t.distance,
          violations.empty() ? "passes our checker" : std::string("checker: ").append(violations.front()).c_str());
    }
    const SolveResult result = solve(inst.problem, heuristic(args.budget_s));
    const Solution* s = solutionOf(result);
    if (!s) {
      std::printf("%-8s %s\n", name, describe(result).c_str());
      return;
    }
    const auto violations = checkSchedule(inst.problem, s->schedule);
    const RouteTotals t = totals(inst, s->schedule);
    const double gap = 100.0 * (t.distance - inst.bks_distance) / inst.bks_distance;
    std::printf("%-8s %-9s %6d %10.2f | %6d %10.2f | %+8.2f %7.1f %6s\n", name, inst.family.c_str(), t.vehicles,
                t.distance, inst.bks_vehicles, inst.bks_distance, gap, s->elapsed_ms / 1000,
                violations.empty() ? "ok" : "FAIL");
    std::fflush(stdout);
    rows.push_back({name, t.vehicles, inst.bks_vehicles, t.distance, inst.bks_distance, s->elapsed_ms / 1000});
  };
  for (const char* name : kSolomon) run(loadSolomon(dir, name), name);
  for (const char* name : kLiLim) run(loadLiLim(dir, name), name);
  return rows;
}

void smallPublicInstances(const Args& args) {
  std::printf(
      "\n== first 8 tasks of each public instance, 3 vehicles: heuristic (1000 iterations) vs brute-force optimum\n");
  const auto dir = dataDir();
  int equal = 0, total = 0;
  auto run = [&](const std::optional<Instance>& loaded, const char* name) {
    if (!loaded || (!args.only.empty() && args.only != name)) return;
    const Instance inst = prefix(*loaded, 8);
    SolveOptions brute;
    brute.solver = SolverKind::BruteForce;
    SolveOptions h = heuristic(10);
    h.max_iterations = 1000;
    const SolveResult b = solve(inst.problem, brute), r = solve(inst.problem, h);
    const Solution *bs = solutionOf(b), *hs = solutionOf(r);
    if (!bs || !hs) {
      std::printf("%-8s brute force: %s; heuristic: %s\n", name, describe(b).c_str(), describe(r).c_str());
      return;
    }
    const RouteTotals bt = totals(inst, bs->schedule), ht = totals(inst, hs->schedule);
    const bool same = std::abs(bs->objective - hs->objective) <= 1e-6 * bs->objective;
    equal += same ? 1 : 0;
    ++total;
    std::printf("%-8s optimum %d veh %8.2f (%6.0f ms) | heuristic %d veh %8.2f (%5.1f ms) %s %s\n", name, bt.vehicles,
                bt.distance, bs->elapsed_ms, ht.vehicles, ht.distance, hs->elapsed_ms, same ? "optimal" : "WORSE",
                checkSchedule(inst.problem, hs->schedule).empty() ? "" : "CHECK FAILED");
    std::fflush(stdout);
  };
  for (const char* name : kSolomon) run(loadSolomon(dir, name), name);
  for (const char* name : kLiLim) run(loadLiLim(dir, name), name);
  std::printf("heuristic optimal on %d of %d\n", equal, total);
}

void officeInstances(const Args& args) {
  if (!args.only.empty()) return;
  std::printf("\n== office-like, CoBot objective: heuristic (1000 iterations) vs CBC proven optimum (10 s budget)\n");
  struct Size {
    std::size_t robots, tasks;
  };
  for (Size size : {Size{1, 10}, Size{1, 15}, Size{1, 20}, Size{2, 10}, Size{3, 8}}) {
    int proven = 0, optimal = 0, n = 0;
    double worst = 1, mip_max_s = 0;
    for (std::uint64_t seed = 1; n < 3 && seed < 50; ++seed) {
      const Problem p = randomProblem(sizedOfficeInstance(size.robots, size.tasks, seed + 100 * size.tasks));
      SolveOptions h = heuristic(10, seed);
      h.max_iterations = 1000;
      const SolveResult hr = solve(p, h);
      const Solution* hs = solutionOf(hr);
      if (!hs) continue;
      SolveOptions mip;
      mip.solver = SolverKind::Mip;
      mip.budget = std::chrono::seconds(10);
      const SolveResult mr = solve(p, mip);
      const Solution* ms = solutionOf(mr);
      if (!ms) continue;
      ++n;
      proven += ms->proven_optimal ? 1 : 0;
      const double ratio = hs->objective / std::max(ms->objective, 1e-9);
      optimal += ratio <= 1 + 1e-9 ? 1 : 0;
      worst = std::max(worst, ratio);
      mip_max_s = std::max(mip_max_s, ms->elapsed_ms / 1000);
      if (!checkSchedule(p, hs->schedule).empty() || !checkSchedule(p, ms->schedule).empty())
        std::printf("CHECK FAILED\n");
    }
    std::printf(
        "%zu robot(s) %2zu tasks: MIP proven %d/%d, slowest %.2f s; heuristic at the MIP's value on %d/%d, worst ratio "
        "%.5f\n",
        size.robots, size.tasks, proven, n, mip_max_s, optimal, n, worst);
    std::fflush(stdout);
  }

  std::printf("\n== office-like, CoBot objective: 1 s answer vs 20 s answer of the heuristic\n");
  for (Size size : {Size{5, 50}, Size{10, 200}}) {
    const Problem p = randomProblem(sizedOfficeInstance(size.robots, size.tasks, 7));
    const SolveResult fast = solve(p, heuristic(1)), slow = solve(p, heuristic(20));
    const Solution *f = solutionOf(fast), *s = solutionOf(slow);
    if (!f || !s) {
      std::printf("%zu robots %zu tasks: %s / %s\n", size.robots, size.tasks, describe(fast).c_str(),
                  describe(slow).c_str());
      continue;
    }
    std::printf("%zu robots %3zu tasks: objective 1 s %.0f, 20 s %.0f (1 s is %+.2f %%)\n", size.robots, size.tasks,
                f->objective, s->objective, 100 * (f->objective - s->objective) / s->objective);
    std::fflush(stdout);
  }
}

void plot(const Args& args, const std::vector<PublicRow>& rows) {
  if (rows.empty()) return;
  std::vector<std::string> labels;
  std::vector<double> gaps, extra;
  for (const PublicRow& r : rows) {
    std::string label = r.name;
    if (r.vehicles > r.bks_vehicles)
      label.append(" (+").append(std::to_string(r.vehicles - r.bks_vehicles)).append(" veh)");
    labels.push_back(std::move(label));
    gaps.push_back(100.0 * (r.distance - r.bks_distance) / r.bks_distance);
  }
  const double target = 1.0;
  const auto file = std::filesystem::path(args.out) / "gap_per_instance.svg";
  writeBarChart(file, {"Distance gap to best-known (vehicles in brackets: over best-known)", "instance", "gap %"},
                labels, gaps, &target);
  std::printf("\nwrote %s\n", file.string().c_str());
}

}  // namespace
}  // namespace cobot::scheduling::bench

int main(int argc, char** argv) {
  using namespace cobot::scheduling::bench;
  Args args;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--budget-s")) {
      args.budget_s = std::stod(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--only")) {
      args.only = argv[i + 1];
    } else if (!std::strcmp(argv[i], "--out")) {
      args.out = argv[i + 1];
    } else {
      std::fprintf(stderr, "usage: %s [--budget-s S] [--only NAME] [--out DIR]\n", argv[0]);
      return 2;
    }
  }
  const auto rows = publicInstances(args);
  plot(args, rows);
  smallPublicInstances(args);
  officeInstances(args);
  return 0;
}
