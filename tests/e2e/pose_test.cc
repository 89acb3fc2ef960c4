// An operator tells a robot where it is (`cobotctl pose`). The robot's fleet entry puts it in
// the wrong one of two look-alike offices (7414 instead of 7412: same size, same door, the
// corridor behind the laser's back), so its scans fit the wrong room as well as the right one
// and it stays there, sure of itself. `cobotctl pose cobot1 7412` moves its estimate onto
// where the simulator has it (the test reads the simulator's ground truth; the robot never
// does), and a task it is given afterwards takes it to the right room.
#include "common/map.h"
#include "tests/e2e/fleet_harness.h"

#include <numbers>

namespace cobot::e2e {
namespace {

const Map& floorMap() {
  static const Map map = std::get<Map>(loadMap(defaultMapPath()));
  return map;
}
Pose2 placePose(const std::string& id) { return floorMap().findPlace(id)->pose; }
double apart(const Pose2& a, const Pose2& b) { return (a.position() - b.position()).norm(); }
double headingApart(const Pose2& a, const Pose2& b) { return std::abs(normalizeAngle(a.theta - b.theta)); }

TEST(Pose, AnOperatorsPoseFixesAWrongStartAndTheRobotNavigatesFromIt) {
  Fleet fleet({.robots = {{"cobot1", "7412"}}, .told_starts = {{"cobot1", "7414"}}});
  ASSERT_TRUE(fleet.ready()) << fleet.logs();
  ASSERT_TRUE(fleet.until([&] { return fleet.truth("cobot1").has_value(); }, fleet.simNow() + 10 * kSecondMs));
  const Pose2 truth = fleet.truth("cobot1")->pose;
  ASSERT_LT(apart(truth, placePose("7412")), 0.05);

  // Some seconds of scans: the robot is sure it is in the look-alike room.
  const TimeMs settled = fleet.simNow() + 5 * kSecondMs;
  fleet.until([] { return false; }, settled);
  const auto before = fleet.latestStatus("cobot1");
  ASSERT_TRUE(before);
  EXPECT_LT(apart(before->pose, placePose("7414")), 0.3);
  EXPECT_GT(apart(before->pose, truth), 3.0);
  EXPECT_EQ(before->pose_confidence, 1.0);

  // Refusals name the problem and change nothing.
  const auto ghost = cobotctl("pose ghost 7412");
  EXPECT_EQ(ghost.code, 6) << ghost.out;
  EXPECT_NE(ghost.out.find("robot 'ghost' was not seen"), std::string::npos) << ghost.out;
  EXPECT_NE(ghost.out.find("the fleet's robots: cobot1"), std::string::npos) << ghost.out;
  const auto off = cobotctl("pose cobot1 80 3 0");
  EXPECT_EQ(off.code, 2) << off.out;
  EXPECT_NE(off.out.find("off map 'office_floor'"), std::string::npos) << off.out;
  const auto word = cobotctl("pose cobot1 18.5 north 90");
  EXPECT_EQ(word.code, 2) << word.out;
  EXPECT_NE(word.out.find("y must be a number, got 'north'"), std::string::npos) << word.out;
  EXPECT_GT(apart(fleet.latestStatus("cobot1")->pose, truth), 3.0);

  // The operator's word: the place the robot really is in.
  const auto told = cobotctl("--json pose cobot1 7412");
  ASSERT_EQ(told.code, 0) << told.out << fleet.logs();
  EXPECT_NE(told.out.find("\"status\": \"success\""), std::string::npos) << told.out;
  std::optional<RobotStatus> after;
  EXPECT_TRUE(fleet.until(
      [&] {
        after = fleet.latestStatus("cobot1");
        return after && apart(after->pose, truth) < 0.1 && after->pose_confidence == 1.0;
      },
      fleet.simNow() + 20 * kSecondMs))
      << (after ? apart(after->pose, truth) : -1.0) << "\n"
      << fleet.logs();
  EXPECT_LT(headingApart(after->pose, truth), 3.0 * std::numbers::pi / 180.0);

  // From there, the next room west: still sure of 7414, it would have driven to 7410's
  // look-alike (7408, 3.5 m further west).
  Task trip;
  trip.type = TaskType::GoToLocation;
  trip.destination = "7410";
  trip.owner_name = "Ana Lima";
  trip.owner_email = "ana@example.org";
  trip.window_start = fleet.clock().now();
  trip.window_end = fleet.clock().now() + 10 * kMinuteMs;
  const auto booked = fleet.book(trip, BookingMode::Now, "cobot1");
  ASSERT_TRUE(booked && booked->status == ReplyStatus::Success) << (booked ? booked->reason : "no reply");
  EXPECT_EQ(fleet.finished(booked->task_id, fleet.simNow() + 5 * kMinuteMs), TaskStatus::Completed) << fleet.logs();
  const auto end = fleet.truth("cobot1");
  ASSERT_TRUE(end);
  EXPECT_LT(apart(end->pose, placePose("7410")), 0.3) << end->pose.x << ", " << end->pose.y;
}

}  // namespace
}  // namespace cobot::e2e
