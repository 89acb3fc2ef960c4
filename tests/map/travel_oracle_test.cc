#include "common/travel_oracle.h"
#include "common/map_svg.h"
#include "tests/map/test_maps.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <thread>

namespace cobot {
namespace {

constexpr double kClearance = 0.35;

double length(const std::vector<Vec2>& path) {
  double sum = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) sum += (path[i] - path[i - 1]).norm();
  return sum;
}

// Every segment of the path keeps the clearance from every wall, and crosses none.
void expectClear(const Map& map, const std::vector<Vec2>& path, double clearance) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Segment s{path[i - 1], path[i]};
    for (const auto& w : map.walls()) {
      ASSERT_FALSE(segmentsIntersect(s, w)) << "segment " << i << " crosses a wall";
      ASSERT_GE(distanceSegmentToSegment(s, w), clearance - 1e-9) << "segment " << i;
    }
  }
}

Place placeAt(std::string id, double x, double y) {
  Place p;
  p.id = p.name = std::move(id);
  p.pose = {x, y, 0};
  return p;
}

using test::defaultMap;

const TravelOracle& defaultOracle() {
  static const TravelOracle oracle = [] {
    const auto start = std::chrono::steady_clock::now();
    TravelOracle o(defaultMap(), {kClearance, 0.5});
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::printf("default map oracle: %zu walls, %zu places, %zu nodes, %zu edges, built in %.1f ms\n",
                defaultMap().walls().size(), defaultMap().places().size(), o.graphNodes(), o.graphEdges(), ms);
    return o;
  }();
  return oracle;
}

TEST(TravelOracle, StraightLineWhenNothingIsInBetween) {
  const Map map("open", {{{0, 5}, {10, 5}}}, {});
  const TravelOracle oracle(map);
  const auto path = oracle.path({1, 1}, {9, 3});
  ASSERT_TRUE(path);
  ASSERT_EQ(path->size(), 2u);
  EXPECT_DOUBLE_EQ(*oracle.distance({1, 1}, {9, 3}), std::hypot(8.0, 2.0));
  EXPECT_EQ(*oracle.travelTime({1, 1}, {9, 3}), static_cast<TimeMs>(std::ceil(std::hypot(8.0, 2.0) / 0.5 * 1000)));
  EXPECT_DOUBLE_EQ(*oracle.distance({2, 2}, {2, 2}), 0.0);
}

TEST(TravelOracle, AroundAWallEndNearTheExactOptimum) {
  // A wall from (0,-1) to (0,1); going from (-2,0) to (2,0) wraps the clearance circle at (0,1).
  const Map map("wall", {{{0, -1}, {0, 1}}}, {});
  const TravelOracle oracle(map, {kClearance, 0.5});
  const Vec2 a(-2, 0), b(2, 0);
  const auto path = oracle.path(a, b);
  ASSERT_TRUE(path);
  expectClear(map, *path, kClearance);
  const double c = kClearance;
  const double toCentre = std::sqrt(5.0);
  const double tangent = std::sqrt(5.0 - c * c);
  const double spread = std::acos(-3.0 / 5.0);  // angle between the centre->a and centre->b
  const double arc = 2 * std::numbers::pi - spread - 2 * std::acos(c / toCentre);
  const double exact = 2 * tangent + c * arc;
  const double got = *oracle.distance(a, b);
  EXPECT_GE(got, exact - 1e-9);
  EXPECT_LE(got, exact * 1.002);  // corner polygons of at most 11.25 degrees per side
  EXPECT_NEAR(got, length(*path), 1e-12);
}

TEST(TravelOracle, RefusesPointsInsideClearanceAndClosedRooms) {
  // A closed 4 m box, and a second box whose only door is too narrow for the clearance.
  Map map("boxes",
          {{{0, 0}, {4, 0}},
           {{4, 0}, {4, 4}},
           {{4, 4}, {0, 4}},
           {{0, 4}, {0, 0}},
           {{10, 0}, {14, 0}},
           {{14, 0}, {14, 4}},
           {{14, 4}, {10, 4}},
           {{10, 4}, {10, 2.3}},
           {{10, 1.7}, {10, 0}}},
          {placeAt("out", -2, 2), placeAt("in", 2, 2), placeAt("narrow", 12, 2)});
  const TravelOracle oracle(map, {kClearance, 0.5});
  EXPECT_TRUE(oracle.isFree({2, 2}));
  EXPECT_FALSE(oracle.isFree({0.2, 2}));
  EXPECT_FALSE(oracle.path({-2, 2}, {2, 2}));
  EXPECT_FALSE(oracle.distance({2, 2}, {-2, 2}));
  EXPECT_FALSE(oracle.travelTime({-2, 2}, {2, 2}));
  EXPECT_FALSE(oracle.path({-2, 2}, {12, 2}));
  EXPECT_FALSE(oracle.path({-2, 2}, {0.2, 2}));  // goal within the clearance of a wall
  EXPECT_FALSE(oracle.path({4.1, 2}, {-2, 2}));  // start within the clearance of a wall
  EXPECT_FALSE(oracle.placeDistance(0, 1));
  EXPECT_FALSE(oracle.placeTravelTime(2, 0));
  EXPECT_FALSE(oracle.placeDistance(0, 7));  // no such place
  EXPECT_EQ(*oracle.placeDistance(1, 1), 0.0);
  // Inside the closed box, paths still work.
  EXPECT_NEAR(*oracle.distance({1, 1}, {3, 3}), std::sqrt(8.0), 1e-12);

  // The same narrow door is passable with a smaller clearance.
  const TravelOracle thin(map, {0.25, 0.5});
  const auto path = thin.path({-2, 2}, {12, 2});
  ASSERT_TRUE(path);
  expectClear(map, *path, 0.25);
}

TEST(TravelOracle, ARobotTooCloseToAWallStartsFromTheNearestFreePointInSight) {
  // A wall along y = 0, and one along y = 4 with a 1.1 m door at x 4.45..5.55.
  const Map map("door", {{{0, 0}, {10, 0}}, {{0, 4}, {4.45, 4}}, {{5.55, 4}, {10, 4}}}, {placeAt("a", 5, 2)});
  const TravelOracle oracle(map, {kClearance, 0.5});
  const Vec2 goal(5, 2);
  // 0.2 m from the wall: no path from there, but from the point 0.15 m farther out.
  const Vec2 hugging(2, 0.2);
  ASSERT_FALSE(oracle.travelTime(hugging, goal));
  const auto from_hugging = oracle.travelTimeFromRobot(hugging, goal);
  ASSERT_TRUE(from_hugging);
  const double expected = 0.15 + (goal - Vec2(2, 0.35)).norm();
  EXPECT_NEAR(static_cast<double>(*from_hugging), expected / 0.5 * 1000.0, 30.0);
  // Turning through the door, 0.2 m from its jamb: the step is to the free lane of the door.
  const Vec2 in_door(4.65, 4.0);
  ASSERT_FALSE(oracle.travelTime(in_door, goal));
  ASSERT_TRUE(oracle.travelTimeFromRobot(in_door, goal));
  // A free pose is unchanged; a point with no free point in sight within reach has none.
  EXPECT_EQ(oracle.travelTimeFromRobot({3, 2}, goal), oracle.travelTime({3, 2}, goal));
  EXPECT_FALSE(oracle.travelTimeFromRobot(hugging, goal, 0.1));
  // Just behind the wall the step is not through it: the way round its west end is longer.
  const auto behind = oracle.travelTimeFromRobot({2, -0.2}, goal);
  ASSERT_TRUE(behind);
  EXPECT_GT(*behind, *from_hugging + 4000) << "2 m west, round the wall end and back";
}

TEST(TravelOracle, PlacesCloserToAWallThanTheClearanceAreUnreachable) {
  const Map map("near", {{{0, 0}, {10, 0}}}, {placeAt("a", 2, 0.3), placeAt("b", 5, 3)});
  const TravelOracle oracle(map, {0.5, 0.5});
  EXPECT_FALSE(oracle.placeDistance(0, 1));
  EXPECT_TRUE(oracle.placeDistance(1, 1));
}

TEST(TravelOracle, RejectsBadOptions) {
  const Map map("m", {{{0, 0}, {1, 0}}}, {});
  EXPECT_THROW(TravelOracle(map, {-0.1, 0.5}), std::invalid_argument);
  EXPECT_THROW(TravelOracle(map, {0.35, 0.0}), std::invalid_argument);
}

TEST(TravelOracle, DefaultMapEveryPairReachableSymmetricAndTriangular) {
  const TravelOracle& oracle = defaultOracle();
  const std::size_t n = defaultMap().places().size();
  ASSERT_GT(n, 30u);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const auto d = oracle.placeDistance(i, j);
      ASSERT_TRUE(d) << defaultMap().places()[i].id << " -> " << defaultMap().places()[j].id;
      EXPECT_EQ(*d, *oracle.placeDistance(j, i));
      const double straight =
          (defaultMap().places()[i].pose.position() - defaultMap().places()[j].pose.position()).norm();
      EXPECT_GE(*d, straight - 1e-9);
      EXPECT_EQ(*oracle.placeTravelTime(i, j), static_cast<TimeMs>(std::ceil(*d / 0.5 * 1000)));
    }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < n; ++k)
        ASSERT_LE(*oracle.placeDistance(i, k), *oracle.placeDistance(i, j) + *oracle.placeDistance(j, k) + 1e-9)
            << i << ' ' << j << ' ' << k;
}

TEST(TravelOracle, DefaultMapPathsMatchDistancesAndKeepClearance) {
  const TravelOracle& oracle = defaultOracle();
  const Map& map = defaultMap();
  const std::size_t n = map.places().size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i * 7 + 3) % n;
    const auto path = oracle.placePath(i, j);
    ASSERT_TRUE(path) << map.places()[i].id << " -> " << map.places()[j].id;
    EXPECT_EQ(path->front(), map.places()[i].pose.position());
    EXPECT_EQ(path->back(), map.places()[j].pose.position());
    EXPECT_NEAR(length(*path), *oracle.placeDistance(i, j), 1e-9);
    EXPECT_NEAR(*oracle.distance(map.places()[j].pose.position(), map.places()[i].pose.position()),
                *oracle.placeDistance(i, j), 1e-9);
    expectClear(map, *path, kClearance);
  }
}

TEST(TravelOracle, DefaultMapOfficesAreFartherByCorridorThanInAStraightLine) {
  // Across the floor from a south office to a north office the walk follows the corridors.
  const Map& map = defaultMap();
  const TravelOracle& oracle = defaultOracle();
  const auto a = map.indexOf("7401"), b = map.indexOf("7434");
  ASSERT_TRUE(a && b);
  const double straight = (map.places()[*a].pose.position() - map.places()[*b].pose.position()).norm();
  EXPECT_GT(*oracle.placeDistance(*a, *b), straight + 1.0);
}

TEST(TravelOracle, ConcurrentQueriesAgreeWithSequentialOnes) {
  const TravelOracle& oracle = defaultOracle();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(0.5, 59.5), y(0.5, 24.5);
  std::vector<std::pair<Vec2, Vec2>> queries;
  while (queries.size() < 16) {
    const Vec2 a(x(rng), y(rng)), b(x(rng), y(rng));
    // The elevator shafts (x 28..32, y 11..14) are the only closed-off space of the floor.
    auto inShaft = [](const Vec2& p) { return p.x() > 28 && p.x() < 32 && p.y() > 11 && p.y() < 14; };
    if (oracle.isFree(a) && oracle.isFree(b) && !inShaft(a) && !inShaft(b)) queries.emplace_back(a, b);
  }
  std::vector<std::optional<double>> sequential, parallel(queries.size());
  for (const auto& [a, b] : queries) sequential.push_back(oracle.distance(a, b));
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < queries.size(); i += 2)
        parallel[i] = oracle.distance(queries[i].first, queries[i].second);
    });
  for (auto& th : threads) th.join();
  for (std::size_t i = 0; i < queries.size(); ++i) {
    EXPECT_EQ(sequential[i], parallel[i]);
    EXPECT_TRUE(sequential[i].has_value()) << queries[i].first.transpose() << " -> " << queries[i].second.transpose();
  }
}

TEST(TravelOracle, DefaultMapPictureWithPaths) {
  const Map& map = defaultMap();
  const TravelOracle& oracle = defaultOracle();
  SvgLayers layers;
  layers.title = "office_floor: shortest paths with 0.35 m clearance";
  const std::pair<const char*, const char*> trips[] = {
      {"7401", "7434"}, {"7441", "7405"}, {"7402", "7447"}, {"7453", "elevator"}, {"7462", "7443"}};
  const char* colours[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e"};
  int k = 0;
  for (const auto& [from, to] : trips) {
    const auto path = oracle.placePath(*map.indexOf(from), *map.indexOf(to));
    ASSERT_TRUE(path) << from << " -> " << to;
    layers.polylines.push_back({*path, colours[k], 0.1, false, std::string(from) + "->" + to});
    layers.circles.push_back({path->front(), 0.25, colours[k], true, 0.0, ""});
    ++k;
  }
  const auto file = std::filesystem::path(COBOT_BINARY_DIR) / "tests" / "office_floor_paths.svg";
  writeSvg(file, map, layers);
  EXPECT_TRUE(std::filesystem::exists(file));
  std::printf("wrote %s\n", file.c_str());
}

// The spatial index must not change any answer: compare with a scan of every wall.
void expectIndexMatchesBruteForce(const Map& map, const TravelOracle& oracle, double clearance, int samples) {
  std::mt19937 rng(5);
  const Vec2 lo = map.bounds().min - Vec2(2, 2), hi = map.bounds().max + Vec2(2, 2);
  std::uniform_real_distribution<double> x(lo.x(), hi.x()), y(lo.y(), hi.y()), len(0.0, 8.0), angle(-3.2, 3.2);
  int blocked = 0;
  for (int i = 0; i < samples; ++i) {
    const Vec2 a(x(rng), y(rng));
    // Mostly short segments (as edges are), some across the whole map, some axis-aligned.
    const double l = i % 10 == 0 ? 10 * len(rng) : len(rng);
    const double t = i % 7 == 0 ? std::round(angle(rng) / (std::numbers::pi / 2)) * std::numbers::pi / 2 : angle(rng);
    const Vec2 b = a + l * Vec2(std::cos(t), std::sin(t));
    bool pointFree = true, segmentFree = true;
    for (const auto& w : map.walls()) {
      pointFree = pointFree && distancePointToSegment(a, w) >= clearance;
      segmentFree = segmentFree && distanceSegmentToSegment({a, b}, w) >= clearance;
    }
    ASSERT_EQ(oracle.isFree(a), pointFree) << a.transpose();
    ASSERT_EQ(oracle.isFree(a, b), segmentFree) << a.transpose() << " -> " << b.transpose();
    blocked += !segmentFree;
  }
  EXPECT_GT(blocked, samples / 10);  // the sample exercises both answers
  EXPECT_LT(blocked, samples * 9 / 10);
}

TEST(TravelOracle, WallIndexAgreesWithBruteForceOnTheDefaultMap) {
  expectIndexMatchesBruteForce(defaultMap(), defaultOracle(), kClearance, 3000);
}

TEST(TravelOracle, Ghc4BuildsAndItsPathsKeepClearance) {
  const auto path = test::ghc4VectorMap();
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  const auto loaded = loadVectorMap(path);
  ASSERT_TRUE(std::holds_alternative<Map>(loaded));
  const Map& map = std::get<Map>(loaded);
  const auto start = std::chrono::steady_clock::now();
  const TravelOracle oracle(map, {kClearance, 0.5});
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf("GHC4 oracle: %zu walls, %zu nodes, %zu edges, built in %.1f ms\n", map.walls().size(),
              oracle.graphNodes(), oracle.graphEdges(), ms);
  // Random free points: whenever a path is found it is valid and as long as reported.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(map.bounds().min.x(), map.bounds().max.x());
  std::uniform_real_distribution<double> y(map.bounds().min.y(), map.bounds().max.y());
  int found = 0;
  for (int q = 0; q < 20; ++q) {
    Vec2 a, b;
    do a = {x(rng), y(rng)};
    while (!oracle.isFree(a));
    do b = {x(rng), y(rng)};
    while (!oracle.isFree(b));
    const auto p = oracle.path(a, b);
    if (!p) continue;
    ++found;
    EXPECT_NEAR(length(*p), *oracle.distance(b, a), 1e-6);
    expectClear(map, *p, kClearance);
  }
  std::printf("GHC4: %d of 20 random free pairs connected\n", found);
  EXPECT_GT(found, 0);
  expectIndexMatchesBruteForce(map, oracle, kClearance, 1000);
}

}  // namespace
}  // namespace cobot
