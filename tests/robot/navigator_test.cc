// The navigator with the real planner on a small hall: it reaches goals, fails unreachable
// ones with the planner's reason, stops for something in front and goes on when it leaves.
#include "robot/executive/navigator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cobot::executive {
namespace {

Map hall() {
  std::vector<Segment> walls = {{{0, 0}, {20, 0}},
                                {{20, 0}, {20, 6}},
                                {{20, 6}, {0, 6}},
                                {{0, 6}, {0, 0}},
                                // a closed closet
                                {{15, 4}, {18, 4}},
                                {{18, 4}, {18, 5.8}},
                                {{18, 5.8}, {15, 5.8}},
                                {{15, 5.8}, {15, 4}}};
  return Map("hall", walls, {});
}

// A scan of nothing, or of one point `ahead` metres in front of the robot.
navigation::LaserScan scanWith(std::optional<double> ahead) {
  navigation::LaserScan scan;
  scan.angle_min = -M_PI / 2;
  scan.angle_increment = M_PI / 180;
  scan.range_min = 0.05;
  scan.range_max = 10.0;
  scan.ranges.assign(181, 11.0f);
  if (ahead) scan.ranges[90] = static_cast<float>(*ahead);
  return scan;
}

// A scan of a round obstacle at `center` (world frame) seen from `pose`; nothing else returns.
navigation::LaserScan scanOfCircle(const Pose2& pose, const Vec2& center, double radius) {
  navigation::LaserScan scan = scanWith(std::nullopt);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double a = pose.theta + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const Vec2 d(std::cos(a), std::sin(a));
    const Vec2 oc = pose.position() - center;
    const double b = oc.dot(d), c = oc.squaredNorm() - radius * radius, disc = b * b - c;
    if (disc < 0) continue;
    const double t = -b - std::sqrt(disc);
    if (t > 0 && t < scan.range_max) scan.ranges[i] = static_cast<float>(t);
  }
  return scan;
}

Pose2 integrate(const Pose2& p, const navigation::Twist& v, double dt) {
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  return {p.x + (c * v.vx - s * v.vy) * dt, p.y + (s * v.vx + c * v.vy) * dt, normalizeAngle(p.theta + v.omega * dt)};
}

class NavigatorTest : public ::testing::Test {
 protected:
  NavigatorTest() : map_(hall()), planner_(map_), navigator_(planner_) {}

  Directive go(std::uint64_t id, Pose2 goal) { return {Directive::Kind::Navigate, id, "goal", goal}; }

  NavigatorStep step(const Directive& d, std::optional<double> obstacle = std::nullopt) {
    const navigation::LaserScan scan = scanWith(obstacle);
    NavigatorStep s = navigator_.update(d, pose_, now_, &scan, now_);
    pose_ = integrate(pose_, s.command, 0.05);
    now_ += 50;
    return s;
  }

  Map map_;
  navigation::GlobalPlanner planner_;
  Navigator navigator_;
  Pose2 pose_{2, 2, 0};
  TimeMs now_ = 0;
};

TEST_F(NavigatorTest, ReachesTheGoal) {
  const Directive d = go(1, {12, 3, 1.0});
  NavigatorStep s;
  for (int i = 0; i < 2000 && s.feedback.state == NavFeedback::State::Working; ++i) s = step(d);
  ASSERT_EQ(s.feedback.state, NavFeedback::State::Arrived);
  EXPECT_EQ(s.feedback.goal_id, 1u);
  EXPECT_LT((pose_.position() - Vec2(12, 3)).norm(), 0.1);
  EXPECT_EQ(s.command, navigation::Twist{});
}

TEST_F(NavigatorTest, AnUnreachableGoalFailsWithThePlannersReason) {
  const NavigatorStep s = step(go(1, {16.5, 5, 0}));
  EXPECT_EQ(s.feedback.state, NavFeedback::State::Failed);
  EXPECT_FALSE(s.feedback.reason.empty());
  EXPECT_EQ(s.command, navigation::Twist{});
}

TEST_F(NavigatorTest, StopsForSomethingInFrontAndGoesOnWhenItLeaves) {
  const Directive d = go(1, {12, 2, 0});
  for (int i = 0; i < 40; ++i) step(d);  // under way
  for (int i = 0; i < 20; ++i) {
    const NavigatorStep s = step(d, 0.5);  // someone steps in front, half a metre away
    EXPECT_TRUE(s.blocked);
    EXPECT_EQ(s.command, navigation::Twist{});
  }
  NavigatorStep s;
  for (int i = 0; i < 2000 && s.feedback.state == NavFeedback::State::Working; ++i) s = step(d);
  EXPECT_EQ(s.feedback.state, NavFeedback::State::Arrived);
  EXPECT_EQ(navigator_.replans(), 0);
}

TEST_F(NavigatorTest, OnceStoppedForSomeoneItDoesNotCreepUpToThem) {
  const Directive d = go(1, {12, 2, 0});
  for (int i = 0; i < 60; ++i) step(d);  // at cruise speed
  // Someone 0.8 m ahead (0.55 m from the front): inside the stopping distance at speed, outside
  // the one at a standstill. The robot brakes and must then stay put until they go.
  int blocked = 0;
  for (int i = 0; i < 10; ++i) blocked += step(d, 0.8).blocked;
  ASSERT_GT(blocked, 0);
  const Vec2 held = pose_.position();
  for (int i = 0; i < 60; ++i) {  // 3 s, less than the replan wait
    EXPECT_TRUE(step(d, 0.8).blocked) << "step " << i;
  }
  EXPECT_LT((pose_.position() - held).norm(), 0.02) << "crept towards the person";
  NavigatorStep s;
  for (int i = 0; i < 2000 && s.feedback.state == NavFeedback::State::Working; ++i) s = step(d);
  EXPECT_EQ(s.feedback.state, NavFeedback::State::Arrived);
}

TEST_F(NavigatorTest, ANavigationThatMakesNoProgressReplansThenFailsWithAReason) {
  const Directive d = go(1, {12, 2, 0});
  step(d);
  const NavigatorOptions options;
  // The base does not move whatever it is told (wedged): the pose stays where it is.
  const Pose2 wedged = pose_;
  NavigatorStep s;
  int steps = 0;
  for (; steps < 4000 && s.feedback.state == NavFeedback::State::Working; ++steps) {
    const navigation::LaserScan scan = scanWith(std::nullopt);
    s = navigator_.update(d, wedged, now_, &scan, now_);
    now_ += 50;
  }
  ASSERT_EQ(s.feedback.state, NavFeedback::State::Failed);
  EXPECT_NE(s.feedback.reason.find("no progress"), std::string::npos) << s.feedback.reason;
  EXPECT_EQ(navigator_.replans(), options.max_stall_replans);
  EXPECT_GE(steps * 50, (options.max_stall_replans + 1) * options.stall_after - 100);
  EXPECT_EQ(s.command, navigation::Twist{});
}

TEST_F(NavigatorTest, WaitsForABlockageThatStaysThenPlansAroundIt) {
  const Vec2 person(8, 2);
  const double radius = 0.25;
  const Directive d = go(1, {12, 2, 0});
  NavigatorStep s;
  int blocked_steps = 0;
  double closest = 1e9;
  for (int i = 0; i < 4000 && s.feedback.state == NavFeedback::State::Working; ++i) {
    const navigation::LaserScan scan = scanOfCircle(pose_, person, radius);
    s = navigator_.update(d, pose_, now_, &scan, now_);
    blocked_steps += s.blocked;
    pose_ = integrate(pose_, s.command, 0.05);
    closest = std::min(closest, (pose_.position() - person).norm());
    now_ += 50;
  }
  EXPECT_EQ(s.feedback.state, NavFeedback::State::Arrived);
  EXPECT_GE(navigator_.replans(), 1);
  EXPECT_GE(blocked_steps * 50, navigation::ObstacleStopOptions{}.replan_after - 50);  // it waited first
  EXPECT_GT(closest, radius + navigation::ObstacleStopOptions{}.robot_radius);
}

TEST(NavigatorBlocked, ABlockageWithNoWayAroundFailsTheNavigationWithAReason) {
  // A corridor 1.2 m wide: something standing in its middle leaves no way past.
  const Map corridor("corridor", {{{0, 0}, {20, 0}}, {{20, 0}, {20, 1.2}}, {{20, 1.2}, {0, 1.2}}, {{0, 1.2}, {0, 0}}},
                     {});
  navigation::GlobalPlanner planner(corridor);
  const NavigatorOptions options;
  Navigator navigator(planner, options);
  const Directive d{Directive::Kind::Navigate, 1, "end", {18, 0.6, 0}};
  const Vec2 person(6, 0.6);
  Pose2 pose{2, 0.6, 0};
  NavigatorStep s;
  TimeMs now = 0, blocked_ms = 0;
  for (; now < 400'000 && s.feedback.state == NavFeedback::State::Working; now += 50) {
    const navigation::LaserScan scan = scanOfCircle(pose, person, 0.25);
    s = navigator.update(d, pose, now, &scan, now);
    blocked_ms += s.blocked ? 50 : 0;
    pose = integrate(pose, s.command, 0.05);
  }
  ASSERT_EQ(s.feedback.state, NavFeedback::State::Failed);
  EXPECT_NE(s.feedback.reason.find("blocked by an obstacle"), std::string::npos) << s.feedback.reason;
  EXPECT_GE(blocked_ms, options.give_up_blocked_after);
  EXPECT_GT((pose.position() - person).norm(), 0.5);
  EXPECT_EQ(s.command, navigation::Twist{});
}

TEST_F(NavigatorTest, ANewGoalIdReplansFromTheCurrentPoseAndHoldStops) {
  for (int i = 0; i < 40; ++i) step(go(1, {12, 2, 0}));
  EXPECT_EQ(step({Directive::Kind::Hold}).command, navigation::Twist{});
  NavigatorStep s;
  for (int i = 0; i < 2000 && s.feedback.state != NavFeedback::State::Arrived; ++i) s = step(go(2, {4, 4, 0}));
  EXPECT_EQ(s.feedback.goal_id, 2u);
  EXPECT_LT((pose_.position() - Vec2(4, 4)).norm(), 0.1);
}

}  // namespace
}  // namespace cobot::executive
