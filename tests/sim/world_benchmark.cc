// Speed of the simulated world: one laser scan ray-cast (grid vs. every wall) on synthetic
// 2500-wall maps and on the GHC4 vector map, and one world step with 10 and 50 robots.
#include "sim/world/world.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <numbers>
#include <random>

namespace cobot::sim {
namespace {

// An office-like lattice: 2 m rooms over 100 m x 50 m, every 34th wall left out as a door.
// 2575 lattice walls minus 76 doors = 2499.
std::vector<Segment> roomLattice() {
  std::vector<Segment> walls;
  int k = 0;
  const auto add = [&](Vec2 a, Vec2 b) {
    if (k++ % 34 != 0) walls.push_back({a, b});
  };
  for (int j = 0; j <= 25; ++j)
    for (int i = 0; i < 50; ++i) add({2.0 * i, 2.0 * j}, {2.0 * i + 2, 2.0 * j});
  for (int i = 0; i <= 50; ++i)
    for (int j = 0; j < 25; ++j) add({2.0 * i, 2.0 * j}, {2.0 * i, 2.0 * j + 2});
  return walls;
}

// 2500 short random walls (clutter, pillars) in a 100 m x 100 m hall: long beams, many cells.
std::vector<Segment> clutteredHall() {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> coord(0, 100), d(-0.5, 0.5);
  std::vector<Segment> walls{{{0, 0}, {100, 0}}, {{100, 0}, {100, 100}}, {{100, 100}, {0, 100}}, {{0, 100}, {0, 0}}};
  while (walls.size() < 2500) {
    const Vec2 a(coord(rng), coord(rng));
    walls.push_back({a, a + Vec2(d(rng), d(rng))});
  }
  return walls;
}

const std::vector<Segment>& ghc4() {
  static const std::vector<Segment> walls = [] {
    const auto r = loadVectorMap("/work/shared/data/maps/ghc4/GHC4_vector.txt");
    return std::holds_alternative<Map>(r) ? std::get<Map>(r).walls() : std::vector<Segment>{};
  }();
  return walls;
}

// A pose inside the building: the first on a 0.5 m lattice with a metre of clearance where
// every beam returns and the mean range exceeds 4 m (an open corridor or hall, not a closet).
Pose2 insidePose(const std::vector<Segment>& walls) {
  if (walls.empty()) return {};
  const WallGrid grid(walls, 1.0);
  LaserConfig laser;
  laser.range_noise = 0.0;
  Vec2 lo = walls.front().a, hi = lo;
  for (const auto& w : walls) {
    lo = lo.cwiseMin(w.a).cwiseMin(w.b);
    hi = hi.cwiseMax(w.a).cwiseMax(w.b);
  }
  for (double y = lo.y(); y < hi.y(); y += 0.5)
    for (double x = lo.x(); x < hi.x(); x += 0.5) {
      if (grid.clearance({x, y}, 1.0) < 1.0) continue;
      const auto ranges = castBeams(grid, {}, {x, y, 0.0}, laser);
      double sum = 0;
      bool all = true;
      for (double r : ranges) {
        all = all && r != kNoReturn;
        sum += r;
      }
      if (all && sum / static_cast<double>(ranges.size()) > 4.0) return {x, y, 0.0};
    }
  return {};
}

void scanWithGrid(benchmark::State& state, const std::vector<Segment>& walls, Pose2 sensor) {
  if (walls.empty()) {
    state.SkipWithError("map data absent");
    return;
  }
  const WallGrid grid(walls, 1.0);
  const LaserConfig laser;
  std::mt19937_64 rng(1);
  std::size_t returns = 0;
  for (auto _ : state) {
    const LaserScan scan = simulateScan(grid, {}, sensor, laser, rng);
    returns = static_cast<std::size_t>(
        std::count_if(scan.ranges.begin(), scan.ranges.end(), [](float r) { return r != kNoReturn; }));
    benchmark::DoNotOptimize(scan);
  }
  state.counters["walls"] = static_cast<double>(walls.size());
  state.counters["returns"] = static_cast<double>(returns);  // of 361 beams: the sensor is inside
}

// The same scan testing every wall with every beam: what the grid saves.
void scanBruteForce(benchmark::State& state, const std::vector<Segment>& walls, Pose2 sensor) {
  if (walls.empty()) {
    state.SkipWithError("map data absent");
    return;
  }
  const LaserConfig laser;
  for (auto _ : state) {
    std::vector<double> ranges(static_cast<std::size_t>(laser.beams));
    for (int i = 0; i < laser.beams; ++i) {
      const double a = sensor.theta + laser.angleMin() + i * laser.angleIncrement();
      const Vec2 dir(std::cos(a), std::sin(a));
      double best = laser.range_max;
      for (const auto& w : walls)
        if (auto t = rayIntersect(sensor.position(), dir, w); t && *t < best) best = *t;
      ranges[static_cast<std::size_t>(i)] = best;
    }
    benchmark::DoNotOptimize(ranges);
  }
}

BENCHMARK_CAPTURE(scanWithGrid, rooms2500, roomLattice(), Pose2{51, 25, 0.3})->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(scanWithGrid, hall2500, clutteredHall(), Pose2{50, 50, 0.3})->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(scanBruteForce, hall2500, clutteredHall(), Pose2{50, 50, 0.3})->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(scanBruteForce, ghc4, ghc4(), insidePose(ghc4()))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(scanWithGrid, ghc4, ghc4(), insidePose(ghc4()))->Unit(benchmark::kMicrosecond);

// One 100 ms step (10 physics ticks, one scan and five odometry messages per robot) with N
// robots driving around the cluttered hall, and three passers-by.
void worldStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  World world(Map("hall", clutteredHall(), {}), {.seed = 1});
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> coord(5, 95);
  std::vector<std::string> ids;
  while (static_cast<int>(ids.size()) < n) {
    RobotConfig c;
    c.id = "r" + std::to_string(ids.size());
    c.start = {coord(rng), coord(rng), 0};
    if (!world.addRobot(c)) ids.push_back(c.id);
  }
  for (int i = 0; i < 3; ++i)
    (void)world.addPerson({.id = "p" + std::to_string(i), .start = {coord(rng), coord(rng), 0}});
  for (auto _ : state) {
    for (const auto& id : ids) (void)world.command(id, {0.5, 0.0, 0.3});
    benchmark::DoNotOptimize(world.step(100));
  }
  state.counters["robots"] = n;
  // Sim seconds per wall second: above 1 the world keeps up with real time.
  state.counters["realtime_factor"] =
      benchmark::Counter(0.1 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(worldStep)->Arg(10)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cobot::sim

BENCHMARK_MAIN();
