// Scheduler speed (issue 7) on seeded office-like problems (CoBot objective): heuristic solve
// time against the number of tasks (10..1000, 10 robots) and of robots (1..50, 200 tasks)
// with a fixed number of ruin-and-recreate iterations, so that the time measures the work;
// and the latency of one incremental re-solve (insertTask) after a new booking at 200 open
// tasks and 10 robots, p50 / p99 / max. Writes solve_time_vs_tasks.svg.
// Run: build/benchmarks/scheduling_speed [--iterations 200] [--bookings 200] [--out DIR]
#include "benchmarks/scheduling/svg_chart.h"
#include "server/scheduling/checker.h"
#include "server/scheduling/random_problem.h"
#include "server/scheduling/solver.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace cobot::scheduling::bench {
namespace {

using Clock = std::chrono::steady_clock;

SolveOptions heuristic(std::size_t iterations) {
  SolveOptions o;
  o.solver = SolverKind::Heuristic;
  o.max_iterations = iterations;
  o.budget = std::chrono::seconds(30);
  return o;
}

struct Timed {
  double ms = 0;
  bool solved = false;
  std::size_t violations = 0;
};

Timed timeSolve(const Problem& p, const SolveOptions& o) {
  const auto t0 = Clock::now();
  const SolveResult r = solve(p, o);
  Timed out;
  out.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  if (const auto* s = std::get_if<Solution>(&r)) {
    out.solved = true;
    out.violations = checkSchedule(p, s->schedule).size();
  }
  return out;
}

Series sweep(const char* what, std::size_t iterations, const std::vector<std::pair<std::size_t, std::size_t>>& sizes,
             bool by_tasks) {
  Series series{std::string(what), {}, {}};
  for (auto [robots, tasks] : sizes) {
    const Problem p = randomProblem(sizedOfficeInstance(robots, tasks, 1));
    const Timed t = timeSolve(p, heuristic(iterations));
    std::printf("%4zu robots %5zu tasks: %9.1f ms %s%s\n", robots, tasks, t.ms, t.solved ? "solved" : "not all placed",
                t.violations ? " CHECK FAILED" : "");
    std::fflush(stdout);
    series.x.push_back(static_cast<double>(by_tasks ? tasks : robots));
    series.y.push_back(t.ms);
  }
  return series;
}

void insertion(std::size_t robots, std::size_t open, std::size_t bookings) {
  Problem p = randomProblem(sizedOfficeInstance(robots, open + bookings, 1));
  const std::vector<Task> candidates(p.tasks.end() - static_cast<std::ptrdiff_t>(bookings), p.tasks.end());
  p.tasks.resize(open - 1);
  const SolveResult base = solve(p, heuristic(500));
  const auto* current = std::get_if<Solution>(&base);
  if (!current) throw std::runtime_error("base schedule not solved");
  SolveOptions fast;
  fast.budget = std::chrono::milliseconds(20);
  std::vector<double> ms;
  std::size_t inserted = 0, by_insertion = 0, invalid = 0;
  for (const Task& booking : candidates) {
    Problem with = p;
    with.tasks.push_back(booking);
    const auto t0 = Clock::now();
    const SolveResult r = insertTask(with, current->schedule, booking.id, fast);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (const auto* s = std::get_if<Solution>(&r)) {
      ++inserted;
      by_insertion += s->solver == "insertion" ? 1 : 0;
      invalid += checkSchedule(with, s->schedule).empty() ? 0 : 1;
    }
  }
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) {
    return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * static_cast<double>(ms.size())))];
  };
  std::printf(
      "insertTask, %zu robots, %zu open tasks, %zu bookings: p50 %.3f ms, p99 %.3f ms, max %.3f ms; "
      "%zu placed (%zu by plain insertion, the rest by a 20 ms re-solve), %zu failed the checker\n",
      robots, open, bookings, at(0.5), at(0.99), ms.back(), inserted, by_insertion, invalid);
}

}  // namespace
}  // namespace cobot::scheduling::bench

int main(int argc, char** argv) {
  using namespace cobot::scheduling::bench;
  std::size_t iterations = 200, bookings = 200;
  std::string out = ".";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--iterations")) {
      iterations = std::stoul(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--bookings")) {
      bookings = std::stoul(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--out")) {
      out = argv[i + 1];
    } else {
      std::fprintf(stderr, "usage: %s [--iterations N] [--bookings N] [--out DIR]\n", argv[0]);
      return 2;
    }
  }
  std::printf("== heuristic solve time, %zu ruin-and-recreate iterations, against tasks (10 robots)\n", iterations);
  const Series by_tasks =
      sweep("10 robots", iterations, {{10, 10}, {10, 20}, {10, 50}, {10, 100}, {10, 200}, {10, 500}, {10, 1000}}, true);
  std::printf("== the same against robots (200 tasks)\n");
  const Series by_robots = sweep("200 tasks (x = robots)", iterations,
                                 {{1, 200}, {2, 200}, {5, 200}, {10, 200}, {20, 200}, {50, 200}}, false);
  std::printf("== one booking into a solved schedule\n");
  insertion(10, 200, bookings);
  const auto file = std::filesystem::path(out) / "solve_time_vs_tasks.svg";
  writeLineChart(file,
                 {"Heuristic solve time (" + std::to_string(iterations) + " LNS iterations)", "tasks (or robots)", "ms",
                  true, true},
                 {by_tasks, by_robots});
  std::printf("wrote %s\n", file.string().c_str());
  return 0;
}
