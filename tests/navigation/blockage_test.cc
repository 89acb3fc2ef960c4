// Planner, follower and obstacle stop together on a kinematic robot with a ray-cast laser: a
// person steps into the corridor, the robot stops, waits, and plans around them.
#include "robot/navigation/obstacle_stop.h"
#include "robot/navigation/path_follower.h"
#include "robot/navigation/planner.h"

#include "tests/navigation/worlds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cobot::navigation {
namespace {

constexpr TimeMs kStepMs = 50;
constexpr double kDt = kStepMs / 1000.0;

std::optional<double> rayCircle(const Vec2& o, const Vec2& d, const Circle& c) {
  const Vec2 m = o - c.center;
  const double b = m.dot(d), disc = b * b - (m.squaredNorm() - c.radius * c.radius);
  if (disc < 0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  return t >= 0 ? std::optional(t) : std::nullopt;
}

LaserScan castScan(const Pose2& pose, const Map& map, const std::optional<Circle>& person) {
  LaserScan scan;
  scan.angle_min = -2.0;
  scan.angle_increment = 4.0 / 240;
  scan.range_min = 0.05;
  scan.range_max = 8.0;
  for (int i = 0; i <= 240; ++i) {
    const double a = pose.theta + scan.angle_min + i * scan.angle_increment;
    const Vec2 d(std::cos(a), std::sin(a));
    double r = 9.0;
    for (const Segment& w : map.walls())
      if (auto t = rayIntersect(pose.position(), d, w)) r = std::min(r, *t);
    if (person)
      if (auto t = rayCircle(pose.position(), d, *person)) r = std::min(r, *t);
    scan.ranges.push_back(static_cast<float>(r));
  }
  return scan;
}

struct Outcome {
  bool arrived = false;
  int replans = 0;
  TimeMs stopped_ms = 0;
  double closest_to_person = 1e9;  // centre to centre
};

// Drives start -> goal for at most `limit_ms`; the person stands at `person` from the start
// and leaves at `person_leaves` (never if negative).
Outcome drive(const Map& map, const Pose2& start, const Pose2& goal, const Circle& person, TimeMs person_leaves,
              TimeMs limit_ms) {
  GlobalPlanner planner(map);
  const ObstacleStopOptions stop_options;
  auto first = planner.plan(start, goal);
  EXPECT_TRUE(std::holds_alternative<Plan>(first));
  if (!std::holds_alternative<Plan>(first)) return {};
  PathFollower follower(std::get<Plan>(first).points, goal.theta);
  BlockageMonitor monitor(stop_options.replan_after);
  Pose2 pose = start;
  Outcome out;
  for (TimeMs now = 0; now < limit_ms; now += kStepMs) {
    const bool present = person_leaves < 0 || now < person_leaves;
    if (present) out.closest_to_person = std::min(out.closest_to_person, (pose.position() - person.center).norm());
    const FollowerOutput step = follower.update(pose, kDt);
    if (step.arrived) {
      out.arrived = true;
      break;
    }
    const LaserScan scan = castScan(pose, map, present ? std::optional(person) : std::nullopt);
    const AheadCheck ahead = checkAhead(scan, step.command, stop_options);
    Twist command = step.command;
    switch (monitor.update(now, ahead.blocked)) {
      case StopAction::Go: break;
      case StopAction::Wait:
        command = {0, 0, 0};
        follower.resetMotion();
        out.stopped_ms += kStepMs;
        break;
      case StopAction::Replan: {
        ++out.replans;
        auto again = planner.plan(pose, goal, blockageObstacles(scan, step.command, pose, stop_options));
        if (auto* plan = std::get_if<Plan>(&again)) follower = PathFollower(plan->points, goal.theta);
        command = {0, 0, 0};
        break;
      }
    }
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    pose = {pose.x + (c * command.vx - s * command.vy) * kDt, pose.y + (s * command.vx + c * command.vy) * kDt,
            normalizeAngle(pose.theta + command.omega * kDt)};
  }
  return out;
}

const Map kHall("hall", testing::box(0, 0, 20, 4), {});

TEST(Blockage, PersonWhoStaysIsPlannedAround) {
  const Circle person{{10, 2}, 0.25};
  const Outcome out = drive(kHall, {2, 2, 0}, {18, 2, 0}, person, -1, 120 * kSecondMs);
  EXPECT_TRUE(out.arrived);
  EXPECT_GE(out.replans, 1);
  EXPECT_GE(out.stopped_ms, ObstacleStopOptions{}.replan_after - kStepMs);
  EXPECT_GT(out.closest_to_person, 0.25 + ObstacleStopOptions{}.robot_radius);
}

TEST(Blockage, PersonWhoLeavesIsWaitedFor) {
  const Circle person{{10, 2}, 0.25};
  const Outcome out = drive(kHall, {2, 2, 0}, {18, 2, 0}, person, 14 * kSecondMs, 120 * kSecondMs);
  EXPECT_TRUE(out.arrived);
  EXPECT_EQ(out.replans, 0);
  EXPECT_GT(out.stopped_ms, 0);
  EXPECT_GT(out.closest_to_person, 0.25 + ObstacleStopOptions{}.robot_radius);
}

}  // namespace
}  // namespace cobot::navigation
