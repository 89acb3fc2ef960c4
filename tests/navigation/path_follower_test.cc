#include "robot/navigation/path_follower.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cobot::navigation {
namespace {

constexpr double kDt = 0.05;

// Moves an omnidirectional base by a robot-frame command for one step.
Pose2 integrate(const Pose2& p, const Twist& cmd, double dt) {
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  return {p.x + (c * cmd.vx - s * cmd.vy) * dt, p.y + (s * cmd.vx + c * cmd.vy) * dt,
          normalizeAngle(p.theta + cmd.omega * dt)};
}

struct Drive {
  Pose2 pose;
  bool arrived = false;
  int steps = 0;
  double max_deviation = 0.0;  // from the path
  double max_speed = 0.0;
  double max_accel = 0.0;
  double max_omega = 0.0;
  bool remaining_never_grew = true;
};

double distanceToPath(const Vec2& p, const std::vector<Vec2>& path) {
  double best = (p - path.front()).norm();
  for (std::size_t i = 1; i < path.size(); ++i)
    best = std::min(best, distancePointToSegment(p, {path[i - 1], path[i]}));
  return best;
}

Drive follow(const std::vector<Vec2>& path, double heading, Pose2 start, const FollowerOptions& o = {}) {
  PathFollower follower(path, heading, o);
  Drive run{start};
  Vec2 last_v = Vec2::Zero();
  double last_remaining = 1e9;
  for (; run.steps < 5000 && !run.arrived; ++run.steps) {
    const FollowerOutput out = follower.update(run.pose, kDt);
    run.arrived = out.arrived;
    const double c = std::cos(run.pose.theta), s = std::sin(run.pose.theta);
    const Vec2 v(c * out.command.vx - s * out.command.vy, s * out.command.vx + c * out.command.vy);
    run.max_speed = std::max(run.max_speed, v.norm());
    run.max_accel = std::max(run.max_accel, (v - last_v).norm() / kDt);
    run.max_omega = std::max(run.max_omega, std::abs(out.command.omega));
    run.remaining_never_grew = run.remaining_never_grew && out.remaining <= last_remaining + 0.02;
    last_v = v;
    last_remaining = out.remaining;
    run.pose = integrate(run.pose, out.command, kDt);
    run.max_deviation = std::max(run.max_deviation, distanceToPath(run.pose.position(), path));
  }
  return run;
}

void expectWithinLimits(const Drive& run, const FollowerOptions& o) {
  EXPECT_LE(run.max_speed, o.max_speed + 1e-9);
  EXPECT_LE(run.max_accel, o.max_accel + 1e-6);
  EXPECT_LE(run.max_omega, o.max_omega + 1e-9);
  EXPECT_TRUE(run.remaining_never_grew);
}

TEST(PathFollower, DrivesAStraightLineAndStopsAtTheGoal) {
  const FollowerOptions o;
  const Drive run = follow({{0, 0}, {5, 0}}, 0.0, {0, 0, 0}, o);
  ASSERT_TRUE(run.arrived);
  EXPECT_NEAR(run.pose.x, 5.0, o.goal_tolerance);
  EXPECT_NEAR(run.pose.y, 0.0, o.goal_tolerance);
  EXPECT_LT(run.max_deviation, 0.01);
  EXPECT_NEAR(run.max_speed, o.max_speed, 1e-9);  // reached cruise speed on 5 m
  expectWithinLimits(run, o);
  // 5 m at 0.75 m/s with 0.5 m/s^2 ramps takes at least 8.2 s.
  EXPECT_GT(run.steps * kDt, 8.0);
}

TEST(PathFollower, TakesACornerCloseToThePath) {
  const FollowerOptions o;
  const std::vector<Vec2> path{{0, 0}, {4, 0}, {4, 4}};
  const Drive run = follow(path, std::numbers::pi / 2, {0, 0, 0}, o);
  ASSERT_TRUE(run.arrived);
  EXPECT_NEAR((run.pose.position() - Vec2(4, 4)).norm(), 0.0, o.goal_tolerance);
  EXPECT_LT(run.max_deviation, 0.1);  // within the planner's margin beyond the robot's radius
  expectWithinLimits(run, o);
}

TEST(PathFollower, TurnsToTheGoalHeading) {
  const FollowerOptions o;
  const Drive run = follow({{0, 0}, {3, 1}}, -2.5, {0, 0, 1.0}, o);
  ASSERT_TRUE(run.arrived);
  EXPECT_NEAR(normalizeAngle(run.pose.theta + 2.5), 0.0, o.heading_tolerance);
  EXPECT_NEAR((run.pose.position() - Vec2(3, 1)).norm(), 0.0, o.goal_tolerance);
  expectWithinLimits(run, o);
}

TEST(PathFollower, TurnsInPlaceWhenAlreadyAtTheGoal) {
  const FollowerOptions o;
  const Drive run = follow({{1, 1}}, 3.0, {1, 1, 0}, o);
  ASSERT_TRUE(run.arrived);
  EXPECT_NEAR(run.pose.x, 1.0, 1e-9);
  EXPECT_NEAR(normalizeAngle(run.pose.theta - 3.0), 0.0, o.heading_tolerance);
}

TEST(PathFollower, RecoversFromStartingOffThePath) {
  const FollowerOptions o;
  const Drive run = follow({{0, 0}, {6, 0}}, 0.0, {0, 0.8, -1.0}, o);
  ASSERT_TRUE(run.arrived);
  EXPECT_NEAR((run.pose.position() - Vec2(6, 0)).norm(), 0.0, o.goal_tolerance);
}

TEST(PathFollower, ReportsRemainingDistanceAndArrival) {
  PathFollower follower({{0, 0}, {3, 0}, {3, 4}}, 0.0);
  EXPECT_NEAR(follower.update({0, 0, 0}, kDt).remaining, 7.0, 1e-9);
  EXPECT_NEAR(follower.update({1.5, 0.1, 0}, kDt).remaining, 5.6, 1e-9);
  EXPECT_NEAR(follower.update({3, 1, 0}, kDt).remaining, 3.0, 1e-9);
  follower.update({3, 2.5, 0}, kDt);
  follower.resetMotion();
  const FollowerOutput done = follower.update({3, 4, 0}, kDt);
  EXPECT_TRUE(done.arrived);
  EXPECT_EQ(done.command, Twist{});
}

TEST(FollowerOptions, RejectsNonsense) {
  FollowerOptions o;
  o.max_accel = -1;
  EXPECT_THROW(PathFollower({{0, 0}}, 0.0, o), std::invalid_argument);
  EXPECT_THROW(PathFollower({}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace cobot::navigation
