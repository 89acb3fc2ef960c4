#include "robot/navigation/clearance_map.h"

#include "tests/navigation/worlds.h"

#include <gtest/gtest.h>

#include <random>

namespace cobot::navigation {
namespace {

using testing::corridorWithRooms;

TEST(ClearanceMap, DistanceMatchesBruteForceUpToTheReach) {
  const Map map = corridorWithRooms();
  const ClearanceMap cmap(map, 0.7);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-1, 25), y(-1, 7);
  for (int i = 0; i < 2000; ++i) {
    const Vec2 p(x(rng), y(rng));
    double brute = 1.0;
    for (const auto& w : map.walls()) brute = std::min(brute, distancePointToSegment(p, w));
    EXPECT_NEAR(cmap.distance(p, 1.0), brute, 1e-12) << p.transpose();
  }
}

TEST(ClearanceMap, MotionCheckMatchesBruteForce) {
  const Map map = corridorWithRooms();
  const ClearanceMap cmap(map);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> x(0, 24), y(0, 6);
  int free = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 a(x(rng), y(rng)), b(x(rng), y(rng));
    double brute = 1e9;
    for (const auto& w : map.walls()) brute = std::min(brute, distanceSegmentToSegment({a, b}, w));
    EXPECT_EQ(cmap.isMotionFree(a, b, 0.35), brute >= 0.35) << a.transpose() << " -> " << b.transpose();
    free += brute >= 0.35;
  }
  EXPECT_GT(free, 50);  // the sample exercised both answers
}

TEST(ClearanceMap, ThinWallBlocksAMotionAcrossIt) {
  const ClearanceMap cmap(std::vector<Segment>{{{5, -50}, {5, 50}}});
  EXPECT_FALSE(cmap.isMotionFree({0, 0}, {10, 0}, 0.35));
  EXPECT_TRUE(cmap.isMotionFree({0, 0}, {4.6, 0}, 0.35));
  EXPECT_FALSE(cmap.isMotionFree({0, 0}, {4.7, 0}, 0.35));
}

TEST(ClearanceMap, ObstaclesCountLikeWalls) {
  ClearanceMap cmap(std::vector<Segment>{{{0, 0}, {10, 0}}});
  EXPECT_TRUE(cmap.isMotionFree({0, 2}, {10, 2}, 0.35));
  cmap.setObstacles({{{5, 2.2}, 0.1}});
  EXPECT_FALSE(cmap.isMotionFree({0, 2}, {10, 2}, 0.35));
  EXPECT_FALSE(cmap.isMotionFreeOfObstacles({0, 2}, {10, 2}, 0.35));
  EXPECT_NEAR(cmap.distance({5, 1.5}, 5.0), 0.6, 1e-12);
  EXPECT_TRUE(cmap.isMotionFree({0, 1.5}, {10, 1.5}, 0.35));
}

}  // namespace
}  // namespace cobot::navigation
