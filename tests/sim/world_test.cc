// The simulated world: ray casting, the base's kinematics, odometry noise, passers-by and
// determinism, on small synthetic maps.
#include "sim/world/world.h"

#include "common/travel_oracle.h"
#include "sim/world/picture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace cobot::sim {
namespace {

constexpr double kPi = std::numbers::pi;

Segment seg(double x1, double y1, double x2, double y2) { return {{x1, y1}, {x2, y2}}; }

Place place(std::string id, std::string name, Pose2 pose) {
  Place p;
  p.id = std::move(id);
  p.name = std::move(name);
  p.pose = pose;
  return p;
}

// A 20 m x 4 m corridor from x=-10 to x=10, y=-2 to y=2, with places at both ends.
Map corridor() {
  std::vector<Segment> walls{seg(-10, -2, 10, -2), seg(10, -2, 10, 2), seg(10, 2, -10, 2), seg(-10, 2, -10, -2)};
  return Map("corridor", walls, {place("west", "West end", {-8, 0, 0}), place("east", "East end", {8, 0, kPi})});
}

RobotConfig robotAt(const std::string& id, Pose2 pose) {
  RobotConfig c;
  c.id = id;
  c.start = pose;
  return c;
}

LaserConfig noiseless() {
  LaserConfig l;
  l.range_noise = 0.0;
  return l;
}

std::size_t centreBeam(const LaserConfig& l) { return static_cast<std::size_t>(l.beams / 2); }

// ---- ray casting -------------------------------------------------------------------------

TEST(Laser, WallAtKnownDistance) {
  const WallGrid grid({seg(3, -5, 3, 5)});
  const LaserConfig l = noiseless();
  const auto ranges = castBeams(grid, {}, Pose2{0, 0, 0}, l);
  ASSERT_EQ(ranges.size(), 361u);
  EXPECT_NEAR(ranges[centreBeam(l)], 3.0, 1e-9);
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const double a = l.angleMin() + static_cast<double>(i) * l.angleIncrement();
    if (std::abs(a) < std::atan2(5.0, 3.0) - 1e-6) {
      EXPECT_NEAR(ranges[i], 3.0 / std::cos(a), 1e-9) << i;
    } else if (std::abs(a) > std::atan2(5.0, 3.0) + 1e-6) {
      EXPECT_EQ(ranges[i], kNoReturn) << i;
    }
  }
}

TEST(Laser, SensorPoseIsApplied) {
  const WallGrid grid({seg(3, -5, 3, 5)});
  const LaserConfig l = noiseless();
  // At x=1 facing +y, the wall at x=3 is 2 m to the right: beam at -90 degrees.
  const auto ranges = castBeams(grid, {}, Pose2{1, 0, kPi / 2}, l);
  const auto right = static_cast<std::size_t>(std::lround((-kPi / 2 - l.angleMin()) / l.angleIncrement()));
  EXPECT_NEAR(ranges[right], 2.0, 1e-9);
  EXPECT_EQ(ranges[centreBeam(l)], kNoReturn);
}

TEST(Laser, SeesAPersonCircleBeforeTheWall) {
  const WallGrid grid({seg(3, -5, 3, 5)});
  const LaserConfig l = noiseless();
  const std::vector<Circle> bodies{{{2.0, 0.0}, 0.25}};
  const auto ranges = castBeams(grid, bodies, Pose2{0, 0, 0}, l);
  EXPECT_NEAR(ranges[centreBeam(l)], 1.75, 1e-9);
  // A beam that misses the circle still reaches the wall.
  EXPECT_NEAR(ranges[centreBeam(l) + 20], 3.0 / std::cos(20 * l.angleIncrement()), 1e-9);
}

TEST(Laser, BodyContainingTheSensorIsIgnored) {
  const WallGrid grid({seg(3, -5, 3, 5)});
  const std::vector<Circle> own{{{0.0, 0.0}, 0.25}};
  EXPECT_NEAR(castBeams(grid, own, Pose2{}, noiseless())[180], 3.0, 1e-9);
}

TEST(Laser, BeyondMaxRangeIsNoReturn) {
  const WallGrid grid({seg(9, -50, 9, 50)});
  LaserConfig l = noiseless();
  const auto far = castBeams(grid, {}, Pose2{}, l);
  for (double r : far) EXPECT_EQ(r, kNoReturn);
  l.range_max = 10.0;
  EXPECT_NEAR(castBeams(grid, {}, Pose2{}, l)[centreBeam(l)], 9.0, 1e-9);
}

TEST(Laser, RangeNoiseHasTheConfiguredStatistics) {
  // A circular wall of radius 3 around the sensor: every beam's true range is 3 (to 1e-4).
  std::vector<Segment> walls;
  constexpr int kSides = 2000;
  for (int i = 0; i < kSides; ++i) {
    const double a = 2 * kPi * i / kSides, b = 2 * kPi * (i + 1) / kSides;
    walls.push_back(seg(3 * std::cos(a), 3 * std::sin(a), 3 * std::cos(b), 3 * std::sin(b)));
  }
  const WallGrid grid(walls, 0.5);
  LaserConfig l;
  l.range_noise = 0.02;
  std::mt19937_64 rng(11);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int k = 0; k < 30; ++k) {
    const LaserScan scan = simulateScan(grid, {}, Pose2{}, l, rng);
    for (float r : scan.ranges) {
      const double e = r - 3.0;
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.02 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.02, 0.02 * 0.05);
}

TEST(Laser, NoisyRangesStayWithinLimits) {
  const WallGrid grid({seg(0.03, -5, 0.03, 5)});
  LaserConfig l;
  l.range_noise = 0.5;
  std::mt19937_64 rng(3);
  const LaserScan scan = simulateScan(grid, {}, Pose2{}, l, rng);
  int clamped = 0;
  for (float r : scan.ranges)
    if (r != kNoReturn) {
      EXPECT_GE(r, scan.range_min);
      EXPECT_LE(r, scan.range_max);
      clamped += r == scan.range_min;
    }
  EXPECT_GT(clamped, 0);
}

// ---- kinematics --------------------------------------------------------------------------

TEST(Kinematics, AccelerationAndVelocityLimitsAreRespected) {
  World world(corridor());
  RobotConfig c = robotAt("r1", {-5, 0, 0});
  ASSERT_FALSE(world.addRobot(c));
  const BaseLimits& lim = c.base;
  Twist previous;
  double top_speed = 0;
  for (int i = 0; i < 300; ++i) {
    ASSERT_FALSE(world.command("r1", {3.0, 1.0, 5.0}));
    world.step(10);
    const Twist t = world.robot("r1")->twist;
    EXPECT_LE(std::hypot(t.vx - previous.vx, t.vy - previous.vy), lim.max_accel * 0.01 + 1e-9);
    EXPECT_LE(std::abs(t.omega - previous.omega), lim.max_alpha * 0.01 + 1e-9);
    EXPECT_LE(std::hypot(t.vx, t.vy), lim.max_speed + 1e-9);
    EXPECT_LE(std::abs(t.omega), lim.max_omega + 1e-9);
    top_speed = std::max(top_speed, std::hypot(t.vx, t.vy));
    previous = t;
  }
  EXPECT_NEAR(top_speed, lim.max_speed, 1e-9);  // it does reach the limit
}

TEST(Kinematics, MotionIsAnExactArc) {
  // Half a turn at 1 rad/s and 0.5 m/s forward: a semicircle of radius 0.5.
  const Pose2 m = motion({0.5, 0.0, 1.0}, kPi);
  EXPECT_NEAR(m.x, 0.0, 1e-12);
  EXPECT_NEAR(m.y, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(m.theta), kPi, 1e-12);
}

TEST(Kinematics, CommandTimeoutStopsTheRobot) {
  World world(corridor());
  RobotConfig c = robotAt("r1", {-5, 0, 0});
  c.command_timeout_ms = 500;
  ASSERT_FALSE(world.addRobot(c));
  ASSERT_FALSE(world.command("r1", {0.5, 0, 0}));
  world.step(400);
  EXPECT_GT(world.robot("r1")->twist.vx, 0.3);  // still following the command
  world.step(1600);
  const RobotState s = world.robot("r1").value();
  EXPECT_EQ(s.twist, Twist{});
  // Accelerating for <= 0.5 s and stopping from 0.5 m/s: well under a metre.
  EXPECT_LT(s.pose.x, -5 + 0.6);
  const double stopped_at = s.pose.x;
  world.step(1000);
  EXPECT_EQ(world.robot("r1")->pose.x, stopped_at);
}

TEST(Kinematics, FreshCommandsKeepTheRobotMoving) {
  World world(corridor());
  ASSERT_FALSE(world.addRobot(robotAt("r1", {-5, 0, 0})));
  for (int i = 0; i < 40; ++i) {  // 4 s at 10 Hz
    ASSERT_FALSE(world.command("r1", {0.5, 0, 0}));
    world.step(100);
  }
  EXPECT_NEAR(world.robot("r1")->twist.vx, 0.5, 1e-9);
  EXPECT_GT(world.robot("r1")->pose.x, -5 + 1.7);
}

TEST(Kinematics, NeverPassesThroughAWall) {
  World world(corridor());
  RobotConfig c = robotAt("r1", {8, 0, 0});
  ASSERT_FALSE(world.addRobot(c));
  for (int i = 0; i < 100; ++i) {  // 10 s full speed into the east wall at x=10
    ASSERT_FALSE(world.command("r1", {1.0, 0, 0}));
    world.step(100);
    ASSERT_LT(world.robot("r1")->pose.x, 10.0 - c.base.radius + 1e-9);
  }
  EXPECT_TRUE(world.robot("r1")->bumped);
  EXPECT_GT(world.robot("r1")->pose.x, 10.0 - c.base.radius - 0.02);  // it did get there
  for (int i = 0; i < 10; ++i) {                                      // and can back away
    ASSERT_FALSE(world.command("r1", {-0.5, 0, 0}));
    world.step(100);
  }
  EXPECT_FALSE(world.robot("r1")->bumped);
  EXPECT_LT(world.robot("r1")->pose.x, 9.5);
}

TEST(Kinematics, ThinDiagonalWallStopsASidewaysRobot) {
  // A zero-thickness wall the robot meets at an angle, driving sideways (vy).
  World world(Map("diag", {seg(0, -3, 3, 0)}, {}));
  ASSERT_FALSE(world.addRobot(robotAt("r1", {0, 0, kPi / 2})));  // facing +y, so +x is its -vy
  for (int i = 0; i < 100; ++i) {
    ASSERT_FALSE(world.command("r1", {0, -0.8, 0}));
    world.step(50);
    ASSERT_GE(distancePointToSegment(world.robot("r1")->pose.position(), seg(0, -3, 3, 0)), 0.25 - 1e-9);
  }
  EXPECT_TRUE(world.robot("r1")->bumped);
}

TEST(Kinematics, RobotsDoNotOverlap) {
  World world(corridor());
  ASSERT_FALSE(world.addRobot(robotAt("a", {-3, 0, 0})));
  ASSERT_FALSE(world.addRobot(robotAt("b", {3, 0, kPi})));
  for (int i = 0; i < 100; ++i) {
    ASSERT_FALSE(world.command("a", {0.8, 0, 0}));
    ASSERT_FALSE(world.command("b", {0.8, 0, 0}));
    world.step(100);
    const auto rs = world.robots();
    ASSERT_GE((rs[0].pose.position() - rs[1].pose.position()).norm(), 0.5 - 1e-9);
  }
}

TEST(Kinematics, StoppedRobotIgnoresCommandsAndRestarts) {
  World world(corridor());
  ASSERT_FALSE(world.addRobot(robotAt("r1", {-5, 0, 0})));
  ASSERT_FALSE(world.command("r1", {0.5, 0, 0}));
  world.step(300);
  ASSERT_FALSE(world.stopRobot("r1"));
  EXPECT_TRUE(world.command("r1", {0.5, 0, 0}).has_value());
  world.step(1000);
  const RobotState s = world.robot("r1").value();
  EXPECT_FALSE(s.running);
  EXPECT_EQ(s.twist, Twist{});  // brought to rest, not teleported
  EXPECT_GT(s.pose.x, -5.0);
  ASSERT_FALSE(world.restartRobot("r1"));
  EXPECT_FALSE(world.command("r1", {0.5, 0, 0}));
  world.step(200);
  EXPECT_GT(world.robot("r1")->twist.vx, 0.0);
}

TEST(World, RefusesWhatItCannotDo) {
  World world(corridor());
  ASSERT_FALSE(world.addRobot(robotAt("r1", {-5, 0, 0})));
  EXPECT_TRUE(world.addRobot(robotAt("r1", {0, 0, 0})));     // duplicate
  EXPECT_TRUE(world.addRobot(robotAt("r2", {-5.2, 0, 0})));  // overlaps r1
  EXPECT_TRUE(world.addRobot(robotAt("r3", {9.9, 0, 0})));   // in the wall
  EXPECT_TRUE(world.command("nobody", {}));
  ASSERT_FALSE(world.addPerson({.id = "p", .start = {0, 0, 0}}));
  EXPECT_TRUE(world.walkTo("p", "nowhere"));
  EXPECT_TRUE(world.stepInFront("p", "nobody"));
  EXPECT_EQ(world.walkTo("q", "east")->reason, "unknown person 'q'");
  RobotConfig too_fast = robotAt("r4", {0, 1, 0});
  too_fast.base.max_speed = 30.0;
  EXPECT_THROW((void)world.addRobot(too_fast), std::invalid_argument);
}

// ---- odometry ----------------------------------------------------------------------------

struct Moments {
  double mean = 0, var = 0;
};
Moments moments(const std::vector<double>& v) {
  Moments m;
  for (double x : v) m.mean += x;
  m.mean /= static_cast<double>(v.size());
  for (double x : v) m.var += (x - m.mean) * (x - m.mean);
  m.var /= static_cast<double>(v.size() - 1);
  return m;
}

TEST(Odometry, StraightDriftHasTheModelledStatistics) {
  OdometryConfig c;
  c.translation_noise = 0.03;
  c.rotation_per_translation = 0.01;
  constexpr double kLength = 4.0;
  constexpr int kSteps = 400, kRuns = 600;
  std::vector<double> along, across, heading;
  for (int run = 0; run < kRuns; ++run) {
    OdometryIntegrator odom(c, 1000 + run);
    for (int i = 0; i < kSteps; ++i) odom.integrate({kLength / kSteps, 0, 0});
    along.push_back(odom.pose().x - kLength);
    across.push_back(odom.pose().y);
    heading.push_back(odom.pose().theta);
  }
  const double t2 = c.translation_noise * c.translation_noise,
               r2 = c.rotation_per_translation * c.rotation_per_translation;
  const Moments a = moments(along), y = moments(across), h = moments(heading);
  // Sample variances of 600 runs are within ~6% (1 sigma) of the truth; allow 25%.
  EXPECT_NEAR(a.mean, 0.0, 4 * std::sqrt(t2 * kLength / kRuns));
  EXPECT_NEAR(a.var, t2 * kLength, 0.25 * t2 * kLength);
  EXPECT_NEAR(h.mean, 0.0, 4 * std::sqrt(r2 * kLength / kRuns));
  EXPECT_NEAR(h.var, r2 * kLength, 0.25 * r2 * kLength);
  // Across: its own noise plus the heading random walk integrated over the path (L^3 / 3).
  const double across_var = t2 * kLength + r2 * kLength * kLength * kLength / 3.0;
  EXPECT_NEAR(y.mean, 0.0, 4 * std::sqrt(across_var / kRuns));
  EXPECT_NEAR(y.var, across_var, 0.25 * across_var);
}

TEST(Odometry, DriftDoesNotDependOnTheStepSize) {
  OdometryConfig c;
  std::vector<double> coarse, fine;
  for (int run = 0; run < 600; ++run) {
    OdometryIntegrator a(c, 5000 + run), b(c, 9000 + run);
    for (int i = 0; i < 20; ++i) a.integrate({0.1, 0, 0});
    for (int i = 0; i < 2000; ++i) b.integrate({0.001, 0, 0});
    coarse.push_back(a.pose().x);
    fine.push_back(b.pose().x);
  }
  const double expected = c.translation_noise * c.translation_noise * 2.0;
  EXPECT_NEAR(moments(coarse).var, expected, 0.25 * expected);
  EXPECT_NEAR(moments(fine).var, expected, 0.25 * expected);
}

TEST(Odometry, RotationDriftHasTheModelledStatistics) {
  OdometryConfig c;
  c.rotation_noise = 0.05;
  std::vector<double> heading;
  for (int run = 0; run < 600; ++run) {
    OdometryIntegrator odom(c, 77 + run);
    for (int i = 0; i < 100; ++i) odom.integrate({0, 0, kPi / 100});  // half a turn in place
    heading.push_back(normalizeAngle(odom.pose().theta - kPi + 1.0) - 1.0);
  }
  const double expected = c.rotation_noise * c.rotation_noise * kPi;
  EXPECT_NEAR(moments(heading).var, expected, 0.25 * expected);
  EXPECT_NEAR(moments(heading).mean, 0.0, 4 * std::sqrt(expected / 600));
}

TEST(Odometry, WorldOdometryFollowsTheTruthInItsOwnFrame) {
  World world(corridor());
  RobotConfig c = robotAt("r1", {-5, 1, 0.3});
  c.odometry.translation_noise = c.odometry.rotation_noise = c.odometry.rotation_per_translation = 0.0;
  ASSERT_FALSE(world.addRobot(c));
  Odometry last;
  for (int i = 0; i < 30; ++i) {
    ASSERT_FALSE(world.command("r1", {0.4, 0.1, 0.2}));
    const StepOutput out = world.step(100);
    ASSERT_EQ(out.odometry.size(), 5u);  // 50 Hz
    last = out.odometry.back();
  }
  EXPECT_EQ(last.stamp, 3000);
  // Without noise, odometry is the true motion expressed from the start pose.
  const Pose2 expected = between(c.start, world.robot("r1")->pose);
  EXPECT_NEAR(last.pose.x, expected.x, 1e-9);
  EXPECT_NEAR(last.pose.y, expected.y, 1e-9);
  EXPECT_NEAR(last.pose.theta, expected.theta, 1e-9);
  EXPECT_EQ(last.twist, world.robot("r1")->twist);
}

// ---- outputs and determinism -------------------------------------------------------------

TEST(World, SensorsComeAtTheirRates) {
  World world(corridor());
  ASSERT_FALSE(world.addRobot(robotAt("r1", {-5, 0, 0})));
  ASSERT_FALSE(world.addPerson({.id = "p", .start = {0, 1, 0}}));
  const StepOutput out = world.step(1000);
  EXPECT_EQ(out.now, 1000);
  EXPECT_EQ(out.odometry.size(), 50u);
  EXPECT_EQ(out.scans.size(), 10u);
  EXPECT_EQ(out.ground_truth.size(), 10u);
  EXPECT_EQ(out.people.size(), 10u);
  EXPECT_EQ(out.scans.front().stamp, 100);
  EXPECT_EQ(out.scans.front().robot_id, "r1");
  EXPECT_EQ(out.scans.front().ranges.size(), 361u);
  EXPECT_EQ(out.odometry.front().stamp, 20);
}

std::vector<StepOutput> drive(std::uint64_t seed, TimeMs chunk) {
  World world(corridor(), {.seed = seed});
  EXPECT_FALSE(world.addRobot(robotAt("a", {-6, 0, 0})));
  EXPECT_FALSE(world.addRobot(robotAt("b", {6, 0.5, kPi})));
  EXPECT_FALSE(world.addPerson({.id = "p", .start = {0, -1.5, 0}}));
  EXPECT_FALSE(world.walkTo("p", "east"));
  std::vector<StepOutput> outs;
  for (TimeMs t = 0; t < 3000; t += 100) {
    EXPECT_FALSE(world.command("a", {0.6, 0.1, 0.2}));
    EXPECT_FALSE(world.command("b", {0.5, 0, -0.1}));
    StepOutput merged;
    for (TimeMs k = 0; k < 100; k += chunk) {
      StepOutput o = world.step(chunk);
      merged.now = o.now;
      for (auto& x : o.odometry) merged.odometry.push_back(std::move(x));
      for (auto& x : o.scans) merged.scans.push_back(std::move(x));
      for (auto& x : o.ground_truth) merged.ground_truth.push_back(std::move(x));
      for (auto& x : o.people) merged.people.push_back(std::move(x));
    }
    outs.push_back(std::move(merged));
  }
  return outs;
}

TEST(Determinism, SameSeedSameTrajectoriesAndScans) {
  const auto a = drive(42, 100), b = drive(42, 100);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "step " << i;
}

TEST(Determinism, SplittingStepsChangesNothing) {
  const auto a = drive(42, 100), b = drive(42, 10);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "step " << i;
}

TEST(Determinism, DifferentSeedDifferentNoiseSameTruth) {
  const auto a = drive(42, 100), b = drive(43, 100);
  EXPECT_NE(a.back().scans.front().ranges, b.back().scans.front().ranges);
  EXPECT_NE(a.back().odometry.back().pose, b.back().odometry.back().pose);
  // The bodies move the same: only the sensors' noise depends on the seed.
  EXPECT_EQ(a.back().ground_truth, b.back().ground_truth);
}

TEST(Determinism, AddingARobotDoesNotChangeAnotherRobotsNoise) {
  const auto odometryOf = [](bool with_other) {
    World world(corridor(), {.seed = 5});
    EXPECT_FALSE(world.addRobot(robotAt("a", {-6, 0, 0})));
    if (with_other) {
      EXPECT_FALSE(world.addRobot(robotAt("z", {6, 0, 0})));
    }
    EXPECT_FALSE(world.command("a", {0.5, 0, 0}));
    return world.step(400).odometry.front();
  };
  EXPECT_EQ(odometryOf(false), odometryOf(true));
}

// ---- passers-by --------------------------------------------------------------------------

double centreRange(const StepOutput& out) {
  const LaserScan& s = out.scans.back();
  return s.ranges[s.ranges.size() / 2];
}

TEST(Passerby, WalksToAPlace) {
  World world(corridor());
  ASSERT_FALSE(world.addPerson({.id = "p", .start = {-8, 0, 0}, .speed = 1.0}));
  ASSERT_FALSE(world.walkTo("p", "East end"));
  world.step(8000);
  EXPECT_EQ(world.people()[0].activity, Activity::Walking);
  EXPECT_NEAR(world.people()[0].pose.x, 0.0, 1e-9);
  world.step(9000);
  EXPECT_EQ(world.people()[0].activity, Activity::Standing);
  EXPECT_NEAR(world.people()[0].pose.x, 8.0, 1e-9);
}

TEST(Passerby, FollowsTheRoutersWaypoints) {
  std::vector<Vec2> asked;
  const Router dogleg = [&](const Vec2& a, const Vec2& b) -> std::optional<std::vector<Vec2>> {
    asked = {a, b};
    return std::vector<Vec2>{a, Vec2(a.x(), 1.5), Vec2(b.x(), 1.5), b};
  };
  World world(corridor(), {}, dogleg);
  ASSERT_FALSE(world.addPerson({.id = "p", .start = {-8, 0, 0}}));
  ASSERT_FALSE(world.walkTo("p", "east"));
  world.step(2000);  // 1.5 m up, then 0.5 m along y = 1.5
  EXPECT_NEAR(world.people()[0].pose.x, -7.5, 1e-9);
  EXPECT_NEAR(world.people()[0].pose.y, 1.5, 1e-9);
  world.step(20000);
  EXPECT_NEAR(world.people()[0].pose.x, 8.0, 1e-9);
  EXPECT_NEAR(world.people()[0].pose.y, 0.0, 1e-9);
  EXPECT_EQ(asked[1], Vec2(8, 0));
}

TEST(Passerby, SteppingInFrontIsSeenAheadAndLeavingClearsIt) {
  World world(corridor());
  RobotConfig c = robotAt("r1", {-2, 0, 0});
  c.laser = noiseless();
  ASSERT_FALSE(world.addRobot(c));
  ASSERT_FALSE(world.addPerson({.id = "p", .start = {3, 1.5, 0}}));
  EXPECT_EQ(centreRange(world.step(100)), kNoReturn);  // the east wall is 12 m away

  ASSERT_FALSE(world.stepInFront("p", "r1"));
  world.step(10000);
  const PersonState p = world.people()[0];
  ASSERT_EQ(p.activity, Activity::InFront);
  EXPECT_NEAR(p.pose.x, -2 + 0.8, 1e-6);
  EXPECT_NEAR(p.pose.y, 0.0, 1e-6);
  EXPECT_NEAR(std::abs(p.pose.theta), kPi, 1e-6);  // facing the robot
  EXPECT_NEAR(centreRange(world.step(100)), 0.8 - 0.25, 1e-5);

  // The robot cannot drive into them.
  for (int i = 0; i < 20; ++i) {
    ASSERT_FALSE(world.command("r1", {0.5, 0, 0}));
    world.step(100);
  }
  EXPECT_GE((world.robot("r1")->pose.position() - p.pose.position()).norm(), 0.5 - 1e-9);
  EXPECT_TRUE(world.robot("r1")->bumped);

  ASSERT_FALSE(world.leave("p"));
  world.step(10000);
  EXPECT_EQ(world.people()[0].activity, Activity::Standing);
  EXPECT_NEAR(world.people()[0].pose.x, 3.0, 1e-6);  // back where they came from
  EXPECT_EQ(centreRange(world.step(100)), kNoReturn);
}

TEST(Passerby, StepsInFrontOfAMovingRobotOnItsPath) {
  World world(corridor());
  ASSERT_FALSE(world.addRobot(robotAt("r1", {-8, 0, kPi / 2})));  // facing +y, driving +x (sideways)
  ASSERT_FALSE(world.addPerson({.id = "p", .start = {2, -1.5, 0}}));
  for (int i = 0; i < 10; ++i) {
    ASSERT_FALSE(world.command("r1", {0, -0.5, 0}));
    world.step(100);
  }
  ASSERT_FALSE(world.stepInFront("p", "r1"));
  for (int i = 0; i < 200 && world.people()[0].activity != Activity::InFront; ++i) {
    ASSERT_FALSE(world.command("r1", {0, -0.5, 0}));
    world.step(100);
  }
  const PersonState p = world.people()[0];
  ASSERT_EQ(p.activity, Activity::InFront);
  const RobotState r = world.robot("r1").value();
  EXPECT_GT(p.pose.x, r.pose.x);  // ahead along its motion, not its heading
  EXPECT_NEAR(p.pose.y, r.pose.y, 0.05);
}

TEST(Passerby, OtherRobotsAreSeenToo) {
  World world(corridor());
  RobotConfig a = robotAt("a", {-2, 0, 0});
  a.laser = noiseless();
  ASSERT_FALSE(world.addRobot(a));
  ASSERT_FALSE(world.addRobot(robotAt("b", {1, 0, 0})));
  const StepOutput out = world.step(100);
  EXPECT_NEAR(out.scans.front().ranges[180], 3.0 - 0.25, 1e-6);
}

TEST(Passerby, WanderingIsSeededAndGoesToPlaces) {
  const auto where = [](std::uint64_t seed) {
    World world(corridor(), {.seed = seed});
    EXPECT_FALSE(world.addPerson({.id = "w", .start = {0, 0, 0}, .wander = true, .dwell_ms = 1000}));
    std::vector<Vec2> stops;
    for (int i = 0; i < 600; ++i) {
      world.step(100);
      const PersonState p = world.people()[0];
      if (p.activity == Activity::Standing && (stops.empty() || stops.back() != p.pose.position()))
        stops.push_back(p.pose.position());
    }
    return stops;
  };
  const auto a = where(1);
  EXPECT_EQ(a, where(1));
  ASSERT_GE(a.size(), 3u);
  for (std::size_t i = 1; i < a.size(); ++i) EXPECT_NEAR(std::abs(a[i].x()), 8.0, 1e-9);
}

TEST(Passerby, WalksAroundWallsAlongTheTravelOraclesRoute) {
  // A 10 m room split by a partition with a gap at the top; the places are on either side.
  const std::vector<Segment> walls{seg(0, 0, 10, 0), seg(10, 0, 10, 10), seg(10, 10, 0, 10), seg(0, 10, 0, 0),
                                   seg(5, 0, 5, 7)};
  const Map map("partition", walls, {place("a", "A", {2, 2, 0}), place("b", "B", {8, 2, 0})});
  const TravelOracle oracle(map);
  World world(map, {}, [&](const Vec2& from, const Vec2& to) { return oracle.path(from, to); });
  ASSERT_FALSE(world.addPerson({.id = "p", .start = {2, 2, 0}}));
  ASSERT_FALSE(world.walkTo("p", "b"));
  Vec2 previous(2, 2);
  double highest = 0;
  for (int i = 0; i < 300 && world.people()[0].activity == Activity::Walking; ++i) {
    world.step(100);
    const Vec2 now = world.people()[0].pose.position();
    for (const auto& w : walls) ASSERT_FALSE(segmentsIntersect({previous, now}, w)) << i;
    highest = std::max(highest, now.y());
    previous = now;
  }
  EXPECT_EQ(world.people()[0].activity, Activity::Standing);
  EXPECT_NEAR((previous - Vec2(8, 2)).norm(), 0.0, 1e-9);
  EXPECT_GT(highest, 7.0);  // went round the partition's end
}

TEST(Passerby, StepsInFrontOfARobotThatRunsAlongAWallInsideTheRoutersClearance) {
  // The oracle keeps 0.35 m from walls; the robot runs east 0.32 m from the north wall, so the
  // spot in front of it is one the oracle refuses as an end. She gets there all the same, and
  // back to a spot by the wall when she leaves.
  const std::vector<Segment> walls{seg(0, 0, 20, 0), seg(20, 0, 20, 3), seg(20, 3, 0, 3), seg(0, 3, 0, 0)};
  const Map map("corridor", walls, {place("a", "A", {2, 1.5, 0})});
  const TravelOracle oracle(map);
  World world(map, {}, [&](const Vec2& from, const Vec2& to) { return oracle.path(from, to); });
  ASSERT_FALSE(world.addRobot(robotAt("r1", {5, 2.68, 0})));
  ASSERT_FALSE(oracle.isFree({5.8, 2.68}));
  ASSERT_FALSE(world.addPerson({.id = "p", .start = {15, 2.75, 0}}));
  ASSERT_FALSE(world.stepInFront("p", "r1"));
  for (int i = 0; i < 300 && world.people()[0].activity != Activity::InFront; ++i) world.step(100);
  ASSERT_EQ(world.people()[0].activity, Activity::InFront);
  EXPECT_NEAR((world.people()[0].pose.position() - Vec2(5.8, 2.68)).norm(), 0.0, 1e-6);
  ASSERT_FALSE(world.leave("p"));
  for (int i = 0; i < 300 && world.people()[0].activity != Activity::Standing; ++i) world.step(100);
  EXPECT_NEAR((world.people()[0].pose.position() - Vec2(15, 2.75)).norm(), 0.0, 1e-6);
}

TEST(OfficeFloor, RobotsAtEveryPlaceSeeWallsAndAPasserbyCrossesNoWall) {
  const auto loaded = loadMap(defaultMapPath());
  if (!std::holds_alternative<Map>(loaded)) GTEST_SKIP() << std::get<MapError>(loaded).message();
  const Map& map = std::get<Map>(loaded);
  const TravelOracle oracle(map);
  World world(map, {.seed = 9}, [&](const Vec2& from, const Vec2& to) { return oracle.path(from, to); });
  for (const auto& p : map.places()) {
    RobotConfig c = robotAt("at-" + p.id, p.pose);
    ASSERT_FALSE(world.addRobot(c)) << p.id;
  }
  const StepOutput out = world.step(100);
  ASSERT_EQ(out.scans.size(), map.places().size());
  for (const auto& scan : out.scans) {
    const auto returns = std::count_if(scan.ranges.begin(), scan.ranges.end(), [](float r) { return r != kNoReturn; });
    EXPECT_GT(returns, 100) << scan.robot_id;  // indoors: most beams hit a wall
  }
  // A passer-by walks from the first place to the last, along the oracle's route.
  const Place& from = map.places().front();
  const Place& to = map.places().back();
  World walk(map, {}, [&](const Vec2& a, const Vec2& b) { return oracle.path(a, b); });
  ASSERT_FALSE(walk.addPerson({.id = "p", .start = from.pose}));
  ASSERT_FALSE(walk.walkTo("p", to.id));
  Vec2 previous = from.pose.position();
  for (int i = 0; i < 2000 && walk.people()[0].activity == Activity::Walking; ++i) {
    walk.step(100);
    const Vec2 now = walk.people()[0].pose.position();
    for (const auto& w : map.walls()) ASSERT_FALSE(segmentsIntersect({previous, now}, w)) << i;
    previous = now;
  }
  EXPECT_NEAR((previous - to.pose.position()).norm(), 0.0, 1e-9);
}

TEST(Picture, ShowsRobotsAndPeople) {
  World world(corridor());
  ASSERT_FALSE(world.addRobot(robotAt("r1", {-5, 0, 0.5})));
  ASSERT_FALSE(world.addPerson({.id = "ana", .start = {2, 1, 0}}));
  ASSERT_FALSE(world.stopRobot("r1"));
  const SvgLayers layers = worldLayers(world, "t");
  ASSERT_EQ(layers.circles.size(), 2u);
  EXPECT_EQ(layers.circles[0].label, "r1");
  EXPECT_EQ(layers.circles[0].heading, 0.5);
  EXPECT_EQ(layers.circles[0].colour, "#7f7f7f");
  EXPECT_EQ(layers.circles[1].label, "ana (standing)");
  const std::string svg = renderSvg(world.map(), layers);
  EXPECT_NE(svg.find("ana (standing)"), std::string::npos);
}

}  // namespace
}  // namespace cobot::sim
