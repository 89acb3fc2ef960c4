#include "robot/localization/correlative_search.h"
#include "robot/localization/localizer.h"
#include "robot/localization/scan_odometry.h"
#include "robot/localization/segment_index.h"
#include "tests/localization/testkit/sim_laser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace cobot::localization {
namespace {

using testkit::Disc;
using testkit::LaserModel;
using testkit::simulateScan;

constexpr double kDeg = std::numbers::pi / 180.0;

double positionError(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }
double headingError(const Pose2& a, const Pose2& b) { return std::abs(normalizeAngle(a.theta - b.theta)); }

TEST(SegmentIndex, RaycastAgreesWithBruteForce) {
  const Map map = testkit::officeFloor();
  const SegmentIndex index(map.walls(), 0.5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-2, 42), uy(-2, 24), ua(-std::numbers::pi, std::numbers::pi);
  for (int i = 0; i < 2000; ++i) {
    const Vec2 o(ux(rng), uy(rng));
    const double a = ua(rng);
    const Vec2 d(std::cos(a), std::sin(a));
    double best = 30.0;
    for (const auto& s : map.walls())
      if (auto t = rayIntersect(o, d, s); t && *t > 1e-9 && *t < best) best = *t;
    const auto hit = index.raycast(o, d, 30.0);
    if (best >= 30.0) {
      EXPECT_FALSE(hit.has_value());
    } else {
      ASSERT_TRUE(hit.has_value());
      EXPECT_NEAR(hit->range, best, 1e-9);
    }
  }
}

TEST(SegmentIndex, NearFindsEverySegmentWithinRadius) {
  const Map map = testkit::officeFloor();
  const SegmentIndex index(map.walls(), 0.5);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> ux(0, 40), uy(0, 22);
  std::vector<int> found;
  for (int i = 0; i < 500; ++i) {
    const Vec2 p(ux(rng), uy(rng));
    index.near(p, 0.7, found);
    for (int k = 0; k < static_cast<int>(map.walls().size()); ++k)
      if (distancePointToSegment(p, map.walls()[k]) <= 0.7) {
        EXPECT_TRUE(std::binary_search(found.begin(), found.end(), k));
      }
  }
}

class ScanMatching : public ::testing::Test {
 protected:
  Map map = testkit::oddRoom();
  SegmentIndex index{map.walls(), 0.5};
  LaserModel laser;
  Pose2 truth{6.0, 4.0, 0.4};
  MatchOptions options;
};

TEST_F(ScanMatching, RecoversKnownPoseFromOffsets) {
  std::mt19937 rng(1);
  laser.noise_sigma = 0.01;
  const auto points = scanPoints(simulateScan(map.walls(), {}, truth, {}, laser, 0, &rng), {}, 120);
  for (const Pose2& offset : {Pose2{0.3, 0, 0}, Pose2{0, -0.3, 0}, Pose2{0, 0, 10 * kDeg}, Pose2{0.2, 0.2, -10 * kDeg},
                              Pose2{-0.25, 0.1, 8 * kDeg}}) {
    const Pose2 start = compose(truth, offset);
    const auto m = matchScan(index, points, start, std::nullopt, {}, options);
    EXPECT_LT(positionError(m.pose, truth), 0.02) << offset.x << " " << offset.y << " " << offset.theta;
    EXPECT_LT(headingError(m.pose, truth), 0.5 * kDeg);
    EXPECT_GT(m.quality.inlier_fraction, 0.95);
    ASSERT_TRUE(m.covariance.has_value());
    EXPECT_GT(m.covariance->trace(), 0.0);
  }
}

TEST_F(ScanMatching, IgnoresAThirdOfPointsOnUnmappedObstacles) {
  // People standing near the robot hide about a third of the beams.
  const std::vector<Disc> people = {
      {{7.2, 4.6}, 0.3}, {{5.0, 5.1}, 0.3}, {{6.5, 2.6}, 0.3}, {{4.6, 3.2}, 0.3}, {{7.6, 3.0}, 0.25}};
  std::mt19937 rng(2);
  laser.noise_sigma = 0.01;
  const auto scan = simulateScan(map.walls(), people, truth, {}, laser, 0, &rng);
  const auto clean = simulateScan(map.walls(), {}, truth, {}, laser, 0, nullptr);
  int blocked = 0;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) blocked += scan.ranges[i] < clean.ranges[i] - 0.1f;
  const double fraction = static_cast<double>(blocked) / scan.ranges.size();
  ASSERT_GT(fraction, 0.28);
  ASSERT_LT(fraction, 0.45);
  const auto points = scanPoints(scan, {}, 150);
  for (const Pose2& offset : {Pose2{0.3, 0, 0}, Pose2{0, 0.2, -10 * kDeg}}) {
    const auto m = matchScan(index, points, compose(truth, offset), std::nullopt, {}, options);
    EXPECT_LT(positionError(m.pose, truth), 0.03);
    EXPECT_LT(headingError(m.pose, truth), 1.0 * kDeg);
    EXPECT_LT(m.quality.inlier_fraction, 0.8);
  }
}

TEST_F(ScanMatching, PeopleHideWallsButAWrongPoseSeesThroughThem) {
  const std::vector<Disc> people = {{{7.2, 4.6}, 0.3}, {{5.0, 5.1}, 0.3}, {{6.5, 2.6}, 0.3}};
  const auto points = scanPoints(simulateScan(map.walls(), people, truth, {}, laser, 0), {}, 150);
  const auto at_truth = evaluateScan(index, points, truth, {}, options);
  EXPECT_LT(at_truth.inlier_fraction, 0.9);   // the people are not on walls ...
  EXPECT_LT(at_truth.beyond_fraction, 0.01);  // ... but nothing is seen through a wall
  const auto wrong = evaluateScan(index, points, compose(truth, Pose2{0.7, 0.7, 30 * kDeg}), {}, options);
  EXPECT_GT(wrong.beyond_fraction, 0.1);
  EXPECT_LT(wrong.inlier_fraction, 0.3);
}

TEST_F(ScanMatching, WindowWithOdometryKeepsEveryPose) {
  // Three poses along a path; the window's odometry factors agree with the scans.
  std::mt19937 rng(3);
  laser.noise_sigma = 0.01;
  const std::vector<Pose2> path = {{3.0, 4.0, 0.0}, {3.4, 4.1, 0.1}, {3.8, 4.3, 0.3}};
  std::vector<std::vector<Vec2>> scans;
  for (const auto& p : path) scans.push_back(scanPoints(simulateScan(map.walls(), {}, p, {}, laser, 0, &rng), {}, 100));
  WindowProblem problem;
  for (std::size_t i = 0; i < path.size(); ++i) {
    problem.poses.push_back(compose(path[i], Pose2{0.15, -0.1, 4 * kDeg}));
    problem.scans.push_back(&scans[i]);
  }
  for (int i = 0; i + 1 < 3; ++i)
    problem.odometry.push_back({i, i + 1, between(path[i], path[i + 1]), {0.02, 0.02, 0.01}});
  const auto solved = solveWindow(index, problem, {}, options);
  ASSERT_EQ(solved.poses.size(), 3u);
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_LT(positionError(solved.poses[i], path[i]), 0.02);
    EXPECT_LT(headingError(solved.poses[i], path[i]), 0.5 * kDeg);
  }
}

TEST(CorrelativeSearch, TrueScanScoresBestNearTruth) {
  const Map map = testkit::oddRoom();
  const DistanceField field(map.walls(), 0.05, 0.5);
  const Pose2 truth{6.0, 4.0, 0.4};
  const auto points = thinned(scanPoints(simulateScan(map.walls(), {}, truth, {}, {}, 0), {}), 60);
  SearchRegion region;
  region.min = field.min();
  region.max = field.max();
  region.theta_half_width = std::numbers::pi;
  region.step = 0.25;
  region.angle_step = 0.087;
  CorrelativeSearch search(field, points, region, 0.3, 0.15);
  std::size_t slices = 0;
  while (!search.run(5000)) ++slices;
  EXPECT_GT(slices, 1u);  // it really ran in slices
  const auto best = search.best(3, 0.5, 0.3);
  ASSERT_FALSE(best.empty());
  EXPECT_LT(positionError(best[0].pose, truth), 0.3);
  EXPECT_LT(headingError(best[0].pose, truth), 6 * kDeg);
}

TEST(LocalizerOptions, RejectsBadValues) {
  LocalizerOptions o;
  EXPECT_FALSE(o.validate().has_value());
  o.match.gates.clear();
  EXPECT_TRUE(o.validate().has_value());
  o = {};
  o.poor_inlier_fraction = 0.9;
  EXPECT_TRUE(o.validate().has_value());
  o = {};
  o.verify_scans = 0;
  EXPECT_TRUE(o.validate().has_value());
  o = {};
  o.hypothesis_margin = 1.5;
  EXPECT_TRUE(o.validate().has_value());
  o = {};
  o.window_size = 0;
  EXPECT_THROW(Localizer(testkit::oddRoom(), o), std::invalid_argument);
  ScanOdometryOptions so;
  EXPECT_FALSE(so.validate().has_value());
  so.heading_step = 0.0;
  EXPECT_THROW(ScanOdometry{so}, std::invalid_argument);
}

// Drives the robot through `motion` (per 100 ms step, robot frame) with noisy odometry and
// range noise, feeding the localizer at 10 Hz; returns the worst position and heading errors
// over the steps after `settle`.
struct Drive {
  Drive() = default;
  explicit Drive(Map m) : map(std::move(m)) {}

  Map map = testkit::oddRoom();
  Localizer localizer{map};
  Pose2 truth{2.0, 1.5, 0.3};
  Pose2 odom;
  TimeMs t = 0;
  std::mt19937 rng{11};
  LaserModel laser{.noise_sigma = 0.01};
  std::vector<Disc> people;

  void step(const Pose2& motion) {
    std::normal_distribution<double> n(0.0, 1.0);
    truth = compose(truth, motion);
    const double d = std::hypot(motion.x, motion.y);
    odom = compose(odom, Pose2{motion.x * (1.0 + 0.03 * n(rng)), motion.y + 0.01 * d * n(rng),
                               motion.theta + 0.05 * std::abs(motion.theta) * n(rng) + 0.02 * d * n(rng)});
    t += 100;
    localizer.addOdometry(odom, t);
    localizer.addScan(simulateScan(map.walls(), people, truth, {}, laser, t, &rng), t);
  }
};

TEST(Localizer, TracksAShortTrajectoryWithNoisyOdometry) {
  Drive drive;
  drive.localizer.setPose(compose(drive.truth, Pose2{0.2, -0.15, 6 * kDeg}), 0);
  double worst_xy = 0.0, worst_th = 0.0;
  for (int i = 0; i < 120; ++i) {
    drive.step(i < 40 ? Pose2{0.05, 0, 0.0} : (i < 60 ? Pose2{0.03, 0, 0.06} : Pose2{0.05, 0, -0.01}));
    const auto e = drive.localizer.estimate();
    if (i >= 3) {
      worst_xy = std::max(worst_xy, positionError(e.pose, drive.truth));
      worst_th = std::max(worst_th, headingError(e.pose, drive.truth));
      EXPECT_EQ(e.state, LocalizationState::Ok) << "step " << i;
    }
  }
  EXPECT_LT(worst_xy, 0.05);
  EXPECT_LT(worst_th, 1.0 * kDeg);
}

TEST(Localizer, DetectsKidnapAndRecoversToTruth) {
  Drive drive;
  drive.localizer.setPose(drive.truth, 0);
  for (int i = 0; i < 20; ++i) drive.step({0.04, 0, 0.01});
  ASSERT_EQ(drive.localizer.estimate().state, LocalizationState::Ok);
  // Carried off 1 m and turned 30 degrees without the wheels knowing.
  drive.truth = compose(drive.truth, Pose2{0.7, 0.7, 30 * kDeg});
  bool noticed = false, recovered = false;
  for (int i = 0; i < 60 && !recovered; ++i) {
    drive.step({0.02, 0, 0.0});
    const auto e = drive.localizer.estimate();
    noticed = noticed || e.state == LocalizationState::Lost || e.state == LocalizationState::Recovering;
    recovered = noticed && e.state == LocalizationState::Ok;
  }
  EXPECT_TRUE(noticed);
  ASSERT_TRUE(recovered);
  const auto e = drive.localizer.estimate();
  EXPECT_LT(positionError(e.pose, drive.truth), 0.05);
  EXPECT_LT(headingError(e.pose, drive.truth), 1.0 * kDeg);
}

TEST(Localizer, FindsItselfWithoutAnInitialPose) {
  Drive drive;
  EXPECT_EQ(drive.localizer.estimate().state, LocalizationState::Lost);
  bool recovered = false;
  for (int i = 0; i < 40 && !recovered; ++i) {
    drive.step({0.0, 0, 0.0});
    recovered = drive.localizer.estimate().state == LocalizationState::Ok;
  }
  ASSERT_TRUE(recovered);
  const auto e = drive.localizer.estimate();
  EXPECT_LT(positionError(e.pose, drive.truth), 0.05);
  EXPECT_LT(headingError(e.pose, drive.truth), 1.0 * kDeg);
}

// An operator's pose (cobotctl pose) fixes what scans cannot: a robot told the wrong one of
// two identical rooms tracks happily in the wrong one until it is told the right one.
TEST(Localizer, SetPoseMovesAConfidentlyWrongEstimateToTheGivenPose) {
  Drive drive(testkit::twinRooms());
  const Pose2 twin{20.0, 0.0, 0.0};
  drive.localizer.setPose(compose(twin, drive.truth), 0);
  for (int i = 0; i < 20; ++i) drive.step({0.04, 0, 0.01});
  auto e = drive.localizer.estimate();
  ASSERT_EQ(e.state, LocalizationState::Ok);
  ASSERT_GT(positionError(e.pose, drive.truth), 19.0);  // in the twin room, and sure of it

  const Pose2 told = compose(drive.truth, Pose2{0.2, -0.15, 5 * kDeg});
  drive.localizer.setPose(told, drive.t, PoseSigma{0.3, 0.15});
  e = drive.localizer.estimate();
  EXPECT_EQ(e.state, LocalizationState::Uncertain);  // until a scan confirms it
  EXPECT_LT(positionError(e.pose, told), 1e-9);
  EXPECT_NEAR(e.covariance(0, 0), 0.09, 1e-9);
  EXPECT_NEAR(e.covariance(2, 2), 0.0225, 1e-9);
  for (int i = 0; i < 20; ++i) {
    drive.step({0.04, 0, -0.01});
    if (i >= 2) {
      EXPECT_EQ(drive.localizer.estimate().state, LocalizationState::Ok) << "step " << i;
    }
  }
  e = drive.localizer.estimate();
  EXPECT_LT(positionError(e.pose, drive.truth), 0.05);
  EXPECT_LT(headingError(e.pose, drive.truth), 1.0 * kDeg);
}

TEST(Localizer, SetPoseEndsAWholeFloorSearchThatCannotChoose) {
  Drive drive(testkit::twinRooms());
  for (int i = 0; i < 30; ++i) drive.step({0.0, 0, 0.0});
  ASSERT_EQ(drive.localizer.estimate().state, LocalizationState::Recovering);  // two equal answers
  drive.localizer.setPose(drive.truth, drive.t);
  for (int i = 0; i < 5; ++i) drive.step({0.03, 0, 0.0});
  const auto e = drive.localizer.estimate();
  EXPECT_EQ(e.state, LocalizationState::Ok);
  EXPECT_LT(positionError(e.pose, drive.truth), 0.05);
  EXPECT_LT(headingError(e.pose, drive.truth), 1.0 * kDeg);
}

// Two look-alike rooms, told apart only by a box in the second one, behind the robot where
// its laser does not look: the whole-floor search cannot choose and accepts neither; once the
// robot turns and the box is not where the second room has it, the first room is taken.
TEST(Localizer, AWholeFloorSearchFollowsLookAlikesUntilOneIsLeft) {
  std::vector<Segment> walls = testkit::twinRooms().walls();
  const std::vector<Segment> box = {{{20.75, 0.75}, {21.25, 0.75}},
                                    {{21.25, 0.75}, {21.25, 1.25}},
                                    {{21.25, 1.25}, {20.75, 1.25}},
                                    {{20.75, 1.25}, {20.75, 0.75}}};
  walls.insert(walls.end(), box.begin(), box.end());
  Drive drive(Map("twin rooms, a box in one", std::move(walls), {}));
  auto wrongAndSure = [&] {
    const auto e = drive.localizer.estimate();
    return e.state == LocalizationState::Ok && positionError(e.pose, drive.truth) > 0.5;
  };
  for (int i = 0; i < 40; ++i) {
    drive.step({0.0, 0, 0.0});
    ASSERT_NE(drive.localizer.estimate().state, LocalizationState::Ok) << "step " << i;  // it cannot know yet
  }
  bool recovered = false;
  for (int i = 0; i < 30 && !recovered; ++i) {
    drive.step({0.0, 0, 0.1});
    ASSERT_FALSE(wrongAndSure()) << "turn step " << i;
    recovered = drive.localizer.estimate().state == LocalizationState::Ok;
  }
  ASSERT_TRUE(recovered);
  const auto e = drive.localizer.estimate();
  EXPECT_LT(positionError(e.pose, drive.truth), 0.05);
  EXPECT_LT(headingError(e.pose, drive.truth), 1.0 * kDeg);
}

TEST(Localizer, SetPoseRejectsANonFinitePoseOrSigma) {
  Localizer localizer(testkit::oddRoom());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(localizer.setPose({nan, 1.0, 0.0}, 0), std::invalid_argument);
  EXPECT_THROW(localizer.setPose({1.0, 1.0, std::numeric_limits<double>::infinity()}, 0), std::invalid_argument);
  EXPECT_THROW(localizer.setPose({1.0, 1.0, 0.0}, 0, PoseSigma{0.0, 0.1}), std::invalid_argument);
  EXPECT_THROW(localizer.setPose({1.0, 1.0, 0.0}, 0, PoseSigma{0.1, -1.0}), std::invalid_argument);
  EXPECT_EQ(localizer.estimate().state, LocalizationState::Lost);  // nothing was taken
}

TEST(ScanOdometry, FitsOneSegmentPerStraightPieceOfAScan) {
  // A corner seen from inside: 30 points along x = 2, then 30 along y = 3, with range noise.
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::vector<Vec2> points;
  for (int i = 0; i < 30; ++i) points.emplace_back(2.0 + noise(rng), 0.1 * i);
  for (int i = 0; i < 30; ++i) points.emplace_back(2.0 - 0.07 * i, 3.0 + noise(rng));
  const auto segments = scanSegments(points, 0.25, 0.03, 0.03, 4);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_NEAR(segments[0].a.x(), 2.0, 0.01);
  EXPECT_NEAR(segments[0].b.x(), 2.0, 0.01);
  EXPECT_NEAR(segments[1].a.y(), 3.0, 0.01);
  EXPECT_NEAR(segments[1].b.y(), 3.0, 0.01);
  // A gap wider than max_gap splits the run; pieces of fewer than min_points are dropped.
  points.insert(points.begin() + 30, Vec2(5.0, 5.0));
  EXPECT_EQ(scanSegments(points, 0.25, 0.03, 0.03, 4).size(), 2u);
}

TEST(ScanOdometry, CorrectsBiasedWheelOdometry) {
  const Map map = testkit::oddRoom();
  std::mt19937 rng(5);
  const LaserModel laser{.noise_sigma = 0.01};
  auto points = [&](const Pose2& p) { return scanPoints(simulateScan(map.walls(), {}, p, {}, laser, 0, &rng), {}); };
  ScanOdometry so;
  const Pose2 start{3.0, 4.0, 0.1};
  Pose2 truth = start, odom = start;
  EXPECT_EQ(so.add(points(truth), odom), Pose2{});
  Pose2 est;
  for (int i = 0; i < 20; ++i) {
    const Pose2 motion{0.08, 0.0, 0.03};
    truth = compose(truth, motion);
    odom = compose(odom, Pose2{motion.x * 1.1, 0.005, motion.theta + 0.05});  // biased, slipping wheels
    est = so.add(points(truth), odom);
    EXPECT_TRUE(so.lastQuality().has_value());
  }
  const Pose2 true_motion = between(start, truth);
  const Pose2 wheel_motion = between(start, odom);
  ASSERT_GT(positionError(wheel_motion, true_motion), 0.15);  // the wheels alone are far off
  EXPECT_LT(positionError(est, true_motion), 0.03);
  EXPECT_LT(headingError(est, true_motion), 0.5 * kDeg);
}

}  // namespace
}  // namespace cobot::localization
