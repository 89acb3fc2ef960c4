// The shared wall grid against brute force over every wall: ray casts, clearance, the walls
// near a point or a segment, and straight-motion checks, on random walls and on GHC4.
#include "common/wall_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>

namespace cobot {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<Segment> randomWalls(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> coord(-20, 20), len(-3, 3);
  std::vector<Segment> walls;
  for (int i = 0; i < n; ++i) {
    const Vec2 a(coord(rng), coord(rng));
    walls.push_back({a, a + Vec2(len(rng), len(rng))});
  }
  // Axis-aligned walls on whole metres, so that ends lie on cell borders.
  for (int i = -10; i < 10; i += 3) {
    walls.push_back({{double(i), -4.0}, {double(i), 4.0}});
    walls.push_back({{-4.0, double(i)}, {4.0, double(i)}});
  }
  return walls;
}

// The first wall along the ray within max_range, testing every wall.
std::optional<double> bruteRay(const std::vector<Segment>& walls, const Vec2& o, const Vec2& dir, double max_range) {
  std::optional<double> best;
  for (const auto& w : walls)
    if (auto t = rayIntersect(o, dir, w); t && *t <= max_range && (!best || *t < *best)) best = t;
  return best;
}

TEST(WallGrid, AgreesWithBruteForceOnRandomWalls) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-20, 20), len(-3, 3), angle(-kPi, kPi);
  std::vector<Segment> walls;
  for (int i = 0; i < 400; ++i) {
    const Vec2 a(coord(rng), coord(rng));
    walls.push_back({a, a + Vec2(len(rng), len(rng))});
  }
  const WallGrid grid(walls, 1.0);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 o(coord(rng) * 1.2, coord(rng) * 1.2);  // some rays start outside the walls' box
    const double a = angle(rng);
    const Vec2 dir(std::cos(a), std::sin(a));
    const std::optional<double> best = bruteRay(walls, o, dir, 15.0);
    const auto got = grid.castRay(o, dir, 15.0);
    ASSERT_EQ(got.has_value(), best.has_value()) << "ray " << i;
    if (best) {
      EXPECT_NEAR(*got, *best, 1e-9);
      ++hits;
    }
    double nearest = 3.0;
    for (const auto& w : walls) nearest = std::min(nearest, distancePointToSegment(o, w));
    EXPECT_NEAR(grid.clearance(o, 3.0), nearest, 1e-12);
  }
  EXPECT_GT(hits, 500);  // the comparison covered hits, not only misses
}

TEST(WallGrid, AgreesWithBruteForceOnGhc4) {
  const auto loaded = loadVectorMap("/work/shared/data/maps/ghc4/GHC4_vector.txt");
  if (!std::holds_alternative<Map>(loaded)) GTEST_SKIP() << "GHC4 data absent";
  const auto& walls = std::get<Map>(loaded).walls();
  ASSERT_EQ(walls.size(), 2509u);
  const WallGrid grid(walls, 1.0);
  const MapBounds b = std::get<Map>(loaded).bounds();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(b.min.x(), b.max.x()), uy(b.min.y(), b.max.y()), angle(-kPi, kPi);
  for (int i = 0; i < 300; ++i) {
    const Vec2 o(ux(rng), uy(rng));
    const double a = angle(rng);
    const Vec2 dir(std::cos(a), std::sin(a));
    const std::optional<double> best = bruteRay(walls, o, dir, 8.0);
    const auto got = grid.castRay(o, dir, 8.0);
    ASSERT_EQ(got.has_value(), best.has_value()) << i;
    if (best) {
      EXPECT_NEAR(*got, *best, 1e-9);
    }
    // A motion of up to 10 m in the same direction, as the planner and the oracle ask.
    const Vec2 to = o + 10.0 * angle(rng) / kPi * dir;
    double brute = 1e9;
    for (const auto& w : walls) brute = std::min(brute, distanceSegmentToSegment({o, to}, w));
    EXPECT_EQ(grid.isMotionFree(o, to, 0.35), brute >= 0.35) << i;
  }
}

// One query of reach r: every wall within r must come, and none from farther than the cells
// near the query can hold. `distance` is the wall's distance to the query, `query` runs it.
template <class Distance, class Query>
void expectTheWallsNear(const std::vector<Segment>& walls, double r, double cell, Distance distance, Query query) {
  std::set<std::uint32_t> seen;
  EXPECT_TRUE(query([&](std::uint32_t k) {
    EXPECT_LT(k, walls.size());
    EXPECT_LE(distance(walls[k]), std::sqrt(2.0) * (r + cell) + 1e-9);
    seen.insert(k);
    return true;
  }));
  for (std::uint32_t k = 0; k < walls.size(); ++k)
    if (distance(walls[k]) <= r) {
      EXPECT_TRUE(seen.count(k)) << "wall " << k;
    }
}

TEST(WallGrid, VisitsEveryWallNearAPointAndOnlyNearOnes) {
  std::mt19937_64 rng(5);
  const std::vector<Segment> walls = randomWalls(rng, 300);
  const double cell = 0.8;
  const WallGrid grid(walls, cell);
  std::uniform_real_distribution<double> coord(-26, 26), reach(0, 4);
  for (int i = 0; i < 1000; ++i) {
    SCOPED_TRACE(i);
    // Every tenth query on a whole metre, every tenth with no reach at all.
    const Vec2 p = i % 10 == 0 ? Vec2(std::round(coord(rng)), std::round(coord(rng))) : Vec2(coord(rng), coord(rng));
    const double r = i % 10 == 5 ? 0.0 : reach(rng);
    expectTheWallsNear(
        walls, r, cell, [&](const Segment& w) { return distancePointToSegment(p, w); },
        [&](auto visit) { return grid.forWallsNear(p, r, visit); });
  }
}

TEST(WallGrid, VisitsEveryWallNearASegmentAndOnlyNearOnes) {
  std::mt19937_64 rng(6);
  const std::vector<Segment> walls = randomWalls(rng, 300);
  const double cell = 1.0;
  const WallGrid grid(walls, cell);
  std::uniform_real_distribution<double> coord(-26, 26), reach(0, 2), len(-12, 12);
  for (int i = 0; i < 1000; ++i) {
    SCOPED_TRACE(i);
    const Vec2 a(coord(rng), coord(rng));
    Vec2 b = a + Vec2(len(rng), len(rng));
    if (i % 7 == 1) b.y() = a.y();  // along a row
    if (i % 7 == 2) b.x() = a.x();  // along a column
    if (i % 7 == 3) b = a;          // no motion at all
    const double r = i % 11 == 0 ? 0.0 : reach(rng);
    expectTheWallsNear(
        walls, r, cell,
        [&](const Segment& w) {
          return distanceSegmentToSegment({a, b}, w);
        },
        [&](auto visit) { return grid.forWallsAlong(a, b, r, visit); });
  }
}

TEST(WallGrid, MotionCheckMatchesBruteForce) {
  std::mt19937_64 rng(8);
  const std::vector<Segment> walls = randomWalls(rng, 150);
  const WallGrid grid(walls, 1.0);
  std::uniform_real_distribution<double> coord(-22, 22), len(-6, 6);
  int free = 0, blocked = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec2 a(coord(rng), coord(rng)), b = a + Vec2(len(rng), len(rng));
    const double clearance = (i % 3) * 0.5;
    double brute = 1e9;
    for (const auto& w : walls) brute = std::min(brute, distanceSegmentToSegment({a, b}, w));
    const bool expected = brute >= clearance;
    EXPECT_EQ(grid.isMotionFree(a, b, clearance), expected) << a.transpose() << " -> " << b.transpose();
    (expected ? free : blocked) += clearance > 0;
  }
  EXPECT_GT(free, 200);  // both answers were exercised
  EXPECT_GT(blocked, 200);
}

TEST(WallGrid, VisitorStopsEarly) {
  const WallGrid grid({{{0, 0}, {10, 0}}, {{0, 1}, {10, 1}}, {{0, 2}, {10, 2}}}, 1.0);
  int calls = 0;
  EXPECT_FALSE(grid.forWallsNear({5, 1}, 1.5, [&](std::uint32_t) { return ++calls < 2; }));
  EXPECT_EQ(calls, 2);
  calls = 0;
  EXPECT_FALSE(grid.forWallsAlong({-1, 1}, {11, 1}, 0.5, [&](std::uint32_t) { return ++calls < 3; }));
  EXPECT_EQ(calls, 3);
  // Far from every wall nothing comes, and the call reports it ran to the end.
  EXPECT_TRUE(grid.forWallsNear({50, 50}, 1.0, [](std::uint32_t) { return false; }));
  EXPECT_TRUE(grid.forWallsAlong({50, 50}, {60, 40}, 1.0, [](std::uint32_t) { return false; }));
}

TEST(WallGrid, NoWallsAndBadCells) {
  const WallGrid empty({}, 1.0);
  EXPECT_EQ(empty.castRay({0, 0}, {1, 0}, 10.0), std::nullopt);
  EXPECT_EQ(empty.clearance({0, 0}, 2.0), 2.0);
  EXPECT_TRUE(empty.isMotionFree({-5, 0}, {5, 0}, 0.35));
  EXPECT_THROW(WallGrid({}, 0.0), std::invalid_argument);
  EXPECT_THROW(WallGrid({}, -1.0), std::invalid_argument);
  EXPECT_THROW(WallGrid({}, std::nan("")), std::invalid_argument);
}

TEST(WallGrid, ExtentIsTheWallsBoundingBox) {
  const WallGrid grid({{{1, 2}, {4, -1}}, {{-3, 0.5}, {0, 7}}}, 0.5);
  EXPECT_EQ(grid.extent().min, Vec2(-3, -1));
  EXPECT_EQ(grid.extent().max, Vec2(4, 7));
  EXPECT_EQ(grid.cellSize(), 0.5);
  EXPECT_EQ(grid.walls().size(), 2u);
}

}  // namespace
}  // namespace cobot
