#include "robot/navigation/obstacle_stop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cobot::navigation {
namespace {

// A 360-beam scan with no returns except at the given robot-frame points.
LaserScan scanOf(const std::vector<Vec2>& points) {
  LaserScan scan;
  scan.angle_min = -std::numbers::pi;
  scan.angle_increment = 2 * std::numbers::pi / 360;
  scan.range_min = 0.05;
  scan.range_max = 10.0;
  scan.ranges.assign(360, 30.0f);
  for (const Vec2& p : points) {
    const auto i =
        static_cast<std::size_t>(std::lround((std::atan2(p.y(), p.x()) - scan.angle_min) / scan.angle_increment)) % 360;
    scan.ranges[i] = static_cast<float>(p.norm());
  }
  return scan;
}

const ObstacleStopOptions kOptions;
const Twist kForward{0.5, 0, 0};

TEST(ObstacleStop, StopsForAPointAheadWithinTheStoppingDistance) {
  const double stop = kOptions.stopDistance(0.5);  // from the front, which is at robot_radius
  EXPECT_NEAR(stop, 0.3 + 0.1 + 0.25, 1e-12);
  const AheadCheck near = checkAhead(scanOf({{0.25 + stop - 0.05, 0.0}}), kForward, kOptions);
  EXPECT_TRUE(near.blocked);
  ASSERT_TRUE(near.gap.has_value());
  EXPECT_NEAR(*near.gap, stop - 0.05, 1e-3);
  EXPECT_FALSE(checkAhead(scanOf({{0.25 + stop + 0.1, 0.0}}), kForward, kOptions).blocked);
  // Slower means a shorter stopping distance.
  EXPECT_FALSE(checkAhead(scanOf({{0.25 + stop - 0.05, 0.0}}), {0.1, 0, 0}, kOptions).blocked);
}

TEST(ObstacleStop, IgnoresPointsBesideOrBehind) {
  EXPECT_FALSE(checkAhead(scanOf({{0.5, 0.5}}), kForward, kOptions).blocked);   // beside
  EXPECT_FALSE(checkAhead(scanOf({{0.5, -0.4}}), kForward, kOptions).blocked);  // beside
  EXPECT_TRUE(checkAhead(scanOf({{0.5, 0.25}}), kForward, kOptions).blocked);   // at the edge
  EXPECT_FALSE(checkAhead(scanOf({{-0.5, 0.0}}), kForward, kOptions).blocked);  // behind
}

TEST(ObstacleStop, LooksWhereTheRobotMoves) {
  const LaserScan left = scanOf({{0.0, 0.6}});
  EXPECT_FALSE(checkAhead(left, kForward, kOptions).blocked);
  EXPECT_TRUE(checkAhead(left, {0, 0.3, 0}, kOptions).blocked);                      // moving sideways to the left
  EXPECT_FALSE(checkAhead(left, {0, -0.3, 0}, kOptions).blocked);                    // away from it
  EXPECT_FALSE(checkAhead(left, {0, 0, 1.0}, kOptions).blocked);                     // turning in place
  EXPECT_TRUE(checkAhead(scanOf({{0.45, 0.45}}), {0.3, 0.3, 0}, kOptions).blocked);  // diagonal
}

TEST(ObstacleStop, NoReturnIsNoObstacle) {
  LaserScan scan = scanOf({});
  scan.ranges[180] = std::numeric_limits<float>::quiet_NaN();  // straight ahead
  scan.ranges[181] = 0.01f;                                    // below range_min
  const AheadCheck check = checkAhead(scan, kForward, kOptions);
  EXPECT_FALSE(check.blocked);
  EXPECT_FALSE(check.gap.has_value());
}

TEST(ObstacleStop, BlockagePointsGoToTheWorldFrame) {
  const LaserScan scan = scanOf({{1.0, 0.0}, {0.0, 1.0}, {5.0, 0.1}});
  const Pose2 pose{10, 20, std::numbers::pi / 2};
  const std::vector<Circle> circles = blockageObstacles(scan, kForward, pose, kOptions);
  ASSERT_EQ(circles.size(), 1u);  // the point beside and the one beyond blockage_range are not it
  EXPECT_NEAR(circles[0].center.x(), 10.0, 1e-3);
  EXPECT_NEAR(circles[0].center.y(), 21.0, 1e-3);
  EXPECT_DOUBLE_EQ(circles[0].radius, kOptions.obstacle_radius);
}

TEST(ObstacleStop, TheMapsWallsAreNotObstacles) {
  // The robot at (10, 20) faces +y; a wall runs across its way at y = 20.5 and a door jamb ends
  // at x = 10.2: a return on either, where the pose puts it, is the map.
  const WallGrid walls({{{5, 20.5}, {15, 20.5}}, {{10.2, 19}, {10.2, 20.4}}});
  const Pose2 pose{10, 20, std::numbers::pi / 2};
  const KnownWalls known{walls, pose};
  const LaserScan wall_ahead = scanOf({{0.5, 0.0}, {0.35, -0.2}});  // the wall; the jamb beside
  EXPECT_TRUE(checkAhead(wall_ahead, kForward, kOptions).blocked);
  EXPECT_FALSE(checkAhead(wall_ahead, kForward, kOptions, &known).blocked);
  EXPECT_TRUE(blockageObstacles(wall_ahead, kForward, pose, kOptions, &walls).empty());
  // Someone in the way, 0.2 m off the wall, is not.
  const LaserScan person = scanOf({{0.3, 0.1}});
  EXPECT_TRUE(checkAhead(person, kForward, kOptions, &known).blocked);
  EXPECT_EQ(blockageObstacles(person, kForward, pose, kOptions, &walls).size(), 1u);
  // A pose estimate off by more than the tolerance no longer explains the wall.
  const KnownWalls lost{walls, Pose2{10, 19.7, std::numbers::pi / 2}};
  EXPECT_TRUE(checkAhead(wall_ahead, kForward, kOptions, &lost).blocked);
}

TEST(BlockageMonitor, WaitsThenReplansWhileTheBlockageStays) {
  BlockageMonitor monitor(5000);
  EXPECT_EQ(monitor.update(0, false), StopAction::Go);
  EXPECT_EQ(monitor.update(100, true), StopAction::Wait);
  EXPECT_EQ(monitor.update(5099, true), StopAction::Wait);
  EXPECT_EQ(monitor.update(5100, true), StopAction::Replan);
  EXPECT_EQ(monitor.update(5200, true), StopAction::Wait);  // the new plan gets its own wait
  EXPECT_EQ(monitor.update(10100, true), StopAction::Replan);
}

TEST(BlockageMonitor, AClearScanStartsTheWaitAgain) {
  BlockageMonitor monitor(5000);
  EXPECT_EQ(monitor.update(0, true), StopAction::Wait);
  EXPECT_EQ(monitor.update(4000, false), StopAction::Go);
  EXPECT_EQ(monitor.update(4100, true), StopAction::Wait);
  EXPECT_EQ(monitor.update(8000, true), StopAction::Wait);
  EXPECT_EQ(monitor.update(9100, true), StopAction::Replan);
}

}  // namespace
}  // namespace cobot::navigation
