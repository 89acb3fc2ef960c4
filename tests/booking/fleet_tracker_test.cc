// FleetTracker: who is alive, from robots' statuses, lost liveliness and the grace period.
#include "server/booking/fleet_tracker.h"

#include <gtest/gtest.h>

namespace cobot::server {
namespace {

constexpr TimeMs kGrace = 15 * kSecondMs;
constexpr TimeMs kStart = 1'000'000;

FleetTracker twoRobots() { return FleetTracker({{.id = "cobot1"}, {.id = "cobot2"}}, kGrace); }

RobotStatus statusOf(const std::string& robot, TaskId task = 0) {
  RobotStatus s;
  s.robot = robot;
  s.pose = {3.0, 4.0, 0.5};
  s.current_task = task;
  s.objects_carried = {"mail"};
  s.eta = kStart + 60'000;
  return s;
}

TEST(FleetTracker, AStatusBecomesTheRobotsState) {
  auto fleet = twoRobots();
  EXPECT_EQ(fleet.onStatus(statusOf("cobot1", 7), kStart), FleetTracker::Arrival::Known);
  const RobotState* r = fleet.find("cobot1");
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(r->seen);
  EXPECT_EQ(r->current_task, 7);
  EXPECT_EQ(r->carrying, std::vector<std::string>{"mail"});
  EXPECT_DOUBLE_EQ(r->pose.x, 3.0);
  EXPECT_EQ(r->last_status, kStart);
  EXPECT_EQ(r->eta, kStart + 60'000);
  EXPECT_EQ(fleet.find("cobot9"), nullptr);
}

TEST(FleetTracker, AnUnconfiguredRobotJoinsAndAnEmptyIdChangesNothing) {
  auto fleet = twoRobots();
  EXPECT_EQ(fleet.onStatus(statusOf("cobot3"), kStart), FleetTracker::Arrival::Joined);
  EXPECT_EQ(fleet.list().size(), 3u);
  EXPECT_EQ(fleet.onStatus(statusOf(""), kStart), FleetTracker::Arrival::Known);
  EXPECT_EQ(fleet.list().size(), 3u);
}

TEST(FleetTracker, ASilentRobotIsGivenUpOnlyAfterItsGraceAndOnce) {
  auto fleet = twoRobots();
  fleet.start(kStart);
  fleet.onStatus(statusOf("cobot1"), kStart);
  fleet.onStatus(statusOf("cobot2"), kStart);
  fleet.onLost("cobot1", kStart + 1000);
  EXPECT_TRUE(fleet.takeGivenUp(kStart + 1000 + kGrace - 1).empty());
  EXPECT_TRUE(fleet.find("cobot1")->alive);
  EXPECT_EQ(fleet.takeGivenUp(kStart + 1000 + kGrace), std::vector<std::string>{"cobot1"});
  EXPECT_FALSE(fleet.find("cobot1")->alive);
  EXPECT_TRUE(fleet.find("cobot2")->alive);
  EXPECT_TRUE(fleet.takeGivenUp(kStart + 10 * kGrace).empty()) << "given up twice";
}

TEST(FleetTracker, ARobotBackWithinItsGraceKeepsBeingAlive) {
  auto fleet = twoRobots();
  fleet.start(kStart);
  fleet.onStatus(statusOf("cobot1"), kStart);
  fleet.onStatus(statusOf("cobot2"), kStart);
  fleet.onLost("cobot1", kStart);
  fleet.onLost("cobot1", kStart + kGrace - 1);  // a second loss does not restart the grace
  EXPECT_EQ(fleet.onStatus(statusOf("cobot1"), kStart + 5000), FleetTracker::Arrival::Known);
  EXPECT_TRUE(fleet.takeGivenUp(kStart + 5 * kGrace).empty());
  EXPECT_TRUE(fleet.find("cobot1")->alive);
}

TEST(FleetTracker, ARobotGivenUpThatReportsAgainReturns) {
  auto fleet = twoRobots();
  fleet.start(kStart);
  fleet.onStatus(statusOf("cobot1"), kStart);
  fleet.onLost("cobot1", kStart);
  fleet.takeGivenUp(kStart + kGrace);
  EXPECT_EQ(fleet.onStatus(statusOf("cobot1"), kStart + 2 * kGrace), FleetTracker::Arrival::Returned);
  EXPECT_TRUE(fleet.find("cobot1")->alive);
  fleet.onLost("cobot9", kStart);  // unknown: nothing
  EXPECT_EQ(fleet.list().size(), 2u);
}

TEST(FleetTracker, AConfiguredRobotNeverHeardFromIsGivenUpAGraceAfterTheStart) {
  auto fleet = twoRobots();
  fleet.start(kStart);
  fleet.onStatus(statusOf("cobot1"), kStart + kGrace);
  EXPECT_TRUE(fleet.takeGivenUp(kStart + kGrace - 1).empty());
  EXPECT_EQ(fleet.takeGivenUp(kStart + kGrace), std::vector<std::string>{"cobot2"});
  // Without start(), the first takeGivenUp() is the start.
  auto later = twoRobots();
  EXPECT_TRUE(later.takeGivenUp(kStart).empty());
  EXPECT_EQ(later.takeGivenUp(kStart + kGrace).size(), 2u);
}

}  // namespace
}  // namespace cobot::server
