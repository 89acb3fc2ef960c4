// The robot's navigation in closed loop with the simulated world on the default floor: the
// navigator (planner, follower, obstacle stop) drives the simulated base from its laser scans,
// with the pose from ground truth (the navigation alone) or from the scan-matching localizer
// fed by the simulated odometry and laser (what cobot-robot runs). On an empty floor every
// navigation arrives, the base never touches a wall, and the robot never stops for an obstacle:
// walls and door jambs are the map, not obstacles. No DDS, no processes: deterministic.
#include "common/travel_oracle.h"
#include "robot/core/robot_runner.h"
#include "robot/executive/navigator.h"
#include "robot/localization/localizer.h"
#include "sim/world/world.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

namespace cobot::executive {
namespace {

constexpr TimeMs kTickMs = robot::RunnerOptions{}.control_period;  // the robot process's control tick

navigation::LaserScan toNav(const sim::LaserScan& s) {
  return {s.angle_min, s.angle_increment, s.range_min, s.range_max, s.ranges};
}
localization::ScanData toData(const sim::LaserScan& s) {
  return {s.stamp, s.angle_min, s.angle_increment, s.ranges, s.range_min, s.range_max};
}

struct Drive {
  bool arrived = false;
  std::string reason;             // of a failed navigation
  TimeMs took = 0;                // sim ms
  int blocked_ticks = 0;          // ticks stopped for an obstacle ahead
  int bumps = 0;                  // ticks the base's translation was blocked by a wall
  double worst_pose_error = 0.0;  // m, estimate against ground truth
};

class ClosedLoop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    map_ = std::make_unique<Map>(std::get<Map>(loadMap(defaultMapPath())));
    planner_ = std::make_unique<navigation::GlobalPlanner>(*map_);
    oracle_ = std::make_unique<TravelOracle>(*map_);
  }
  static void TearDownTestSuite() {
    oracle_.reset();
    planner_.reset();
    map_.reset();
  }

  static const Place& place(std::string_view id) { return map_->places()[*map_->indexOf(id)]; }

  // Drives from place `from` to place `to`, within a generous bound of sim time.
  static Drive drive(const Place& from, const Place& to, bool localize, std::uint64_t seed = 1) {
    sim::World world(*map_, {.seed = seed});
    sim::RobotConfig config;
    config.id = "r";
    config.start = from.pose;
    EXPECT_FALSE(world.addRobot(config));
    std::unique_ptr<localization::Localizer> localizer;
    if (localize) {
      localizer = std::make_unique<localization::Localizer>(*map_);
      localizer->setPose(from.pose, 0);
    }
    Navigator navigator(*planner_);
    const Directive go{Directive::Kind::Navigate, 1, to.id, to.pose};
    const double metres = oracle_->distance(from.pose.position(), to.pose.position()).value_or(0.0);
    const TimeMs bound = static_cast<TimeMs>((30.0 + 4.0 * metres) * kSecondMs);

    Drive out;
    navigation::LaserScan scan;
    TimeMs scan_stamp = -1;
    for (TimeMs now = 0; now <= bound; now += kTickMs) {
      const Pose2 truth = world.robots()[0].pose;
      const Pose2 pose = localizer ? localizer->estimate().pose : truth;
      out.worst_pose_error = std::max(out.worst_pose_error, (pose.position() - truth.position()).norm());
      const NavigatorStep step = navigator.update(go, pose, now, scan_stamp >= 0 ? &scan : nullptr, scan_stamp);
      if (step.feedback.state != NavFeedback::State::Working) {
        out.arrived = step.feedback.state == NavFeedback::State::Arrived;
        out.reason = step.feedback.reason;
        out.took = now;
        return out;
      }
      out.blocked_ticks += step.blocked;
      world.command("r", {step.command.vx, step.command.vy, step.command.omega});
      const sim::StepOutput sensed = world.step(kTickMs);
      out.bumps += world.robots()[0].bumped;
      for (const auto& o : sensed.odometry)
        if (localizer) localizer->addOdometry(o.pose, o.stamp);
      for (const auto& s : sensed.scans) {
        if (localizer) localizer->addScan(toData(s), s.stamp);
        scan = toNav(s);
        scan_stamp = s.stamp;
      }
    }
    out.reason = "still working after " + std::to_string(bound / kSecondMs) + " s";
    out.took = bound;
    return out;
  }

  static std::string describe(const Place& from, const Place& to, const Drive& d) {
    return from.id + " -> " + to.id + ": " + (d.arrived ? "arrived" : "failed (" + d.reason + ")") + " in " +
           std::to_string(d.took / kSecondMs) + " s, " + std::to_string(d.blocked_ticks) + " ticks stopped, " +
           std::to_string(d.bumps) + " bumps, pose error up to " + std::to_string(d.worst_pose_error) + " m";
  }

  static std::unique_ptr<Map> map_;
  static std::unique_ptr<navigation::GlobalPlanner> planner_;
  static std::unique_ptr<TravelOracle> oracle_;
};

std::unique_ptr<Map> ClosedLoop::map_;
std::unique_ptr<navigation::GlobalPlanner> ClosedLoop::planner_;
std::unique_ptr<TravelOracle> ClosedLoop::oracle_;

// Starts in rooms whose doors turn straight into a corridor bend or sit near a wall's end.
const std::vector<std::string> kStarts = {"7441", "7443", "lobby", "7401", "7462"};

TEST_F(ClosedLoop, FromEveryStartEveryPlaceIsReachedWithoutStoppingForWalls) {
  for (const auto& start : kStarts) {
    const Place& from = place(start);
    for (const Place& to : map_->places()) {
      if (to.id == from.id) continue;
      const Drive d = drive(from, to, /*localize=*/false);
      EXPECT_TRUE(d.arrived) << describe(from, to, d);
      EXPECT_EQ(d.blocked_ticks, 0) << describe(from, to, d);
      EXPECT_EQ(d.bumps, 0) << describe(from, to, d);
    }
  }
}

// With the localizer in the loop, as cobot-robot runs: the navigations out of the two rooms
// where robots used to wait at the door for good, to both ends of the floor and the kitchen
// (7447), and through the east connector (7431 -> 7434: 10 m between two bare parallel walls,
// where only odometry holds the estimate along the passage; with loose odometry factors it
// jumped 0.4 m ahead there). The estimate stays within 0.3 m.
TEST_F(ClosedLoop, WithTheLocalizerInTheLoopTheRobotGetsOutOfItsRoomAndArrives) {
  const std::vector<std::pair<std::string, std::string>> trips = {
      {"7441", "7442"}, {"7441", "7461"}, {"7441", "7447"}, {"7443", "7405"}, {"7443", "lobby"}, {"7431", "7434"}};
  for (std::uint64_t seed = 1; seed <= 2; ++seed)
    for (const auto& [a, b] : trips) {
      const Place& from = place(a);
      const Place& to = place(b);
      const Drive d = drive(from, to, /*localize=*/true, seed);
      EXPECT_TRUE(d.arrived) << describe(from, to, d) << " (seed " << seed << ")";
      EXPECT_EQ(d.blocked_ticks, 0) << describe(from, to, d) << " (seed " << seed << ")";
      EXPECT_LT(d.worst_pose_error, 0.3) << describe(from, to, d) << " (seed " << seed << ")";
    }
}

}  // namespace
}  // namespace cobot::executive
