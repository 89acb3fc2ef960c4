#include "server/scheduling/random_problem.h"

#include <cmath>
#include <random>

namespace cobot::scheduling {

Problem randomProblem(const RandomProblemOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> x(0.0, o.floor_width_m), y(0.0, o.floor_depth_m), unit(0.0, 1.0);
  Problem p;
  p.now = 0;
  std::vector<std::pair<double, double>> at(o.locations);
  for (auto& point : at) point = {x(rng), y(rng)};
  auto travel = [&](std::size_t a, std::size_t b) {
    const double d = std::hypot(at[a].first - at[b].first, at[a].second - at[b].second);
    return static_cast<TimeMs>(std::ceil(d / o.speed_mps * 1000.0));
  };
  p.travel.ms.assign(o.locations, std::vector<TimeMs>(o.locations, 0));
  for (std::size_t a = 0; a < o.locations; ++a) {
    for (std::size_t b = 0; b < o.locations; ++b) p.travel.ms[a][b] = travel(a, b);
  }
  std::uniform_int_distribution<std::size_t> place(0, o.locations - 1);
  for (std::size_t r = 0; r < o.robots; ++r)
    p.robots.push_back({"cobot" + std::to_string(r + 1), place(rng), 0, std::nullopt});
  std::uniform_int_distribution<TimeMs> service(20 * kSecondMs, 90 * kSecondMs), start(0, o.horizon),
      slack(o.min_slack, o.max_slack);
  std::uniform_int_distribution<std::size_t> robot(0, o.robots - 1);
  for (std::size_t i = 0; i < o.tasks; ++i) {
    Task t;
    t.id = static_cast<TaskId>(i + 1);
    t.entry = place(rng);
    t.exit = unit(rng) < o.delivery_share ? place(rng) : t.entry;
    t.duration = service(rng) + travel(t.entry, t.exit);
    t.window_start = start(rng);
    t.window_end = t.window_start + t.duration + slack(rng);
    t.priority = static_cast<double>(1 + rng() % 3);
    if (unit(rng) < o.pinned_share) t.robot = p.robots[robot(rng)].id;
    p.tasks.push_back(std::move(t));
  }
  return p;
}

RandomProblemOptions sizedOfficeInstance(std::size_t robots, std::size_t tasks, std::uint64_t seed) {
  const TimeMs per_robot = static_cast<TimeMs>(tasks / robots + 1);
  RandomProblemOptions o;
  o.robots = robots;
  o.tasks = tasks;
  o.locations = std::min<std::size_t>(60, tasks + 5);
  o.horizon = per_robot * 3 * kMinuteMs;
  o.min_slack = 10 * kMinuteMs;
  o.max_slack = 10 * kMinuteMs + per_robot * 2 * kMinuteMs;
  o.seed = seed;
  return o;
}

}  // namespace cobot::scheduling
