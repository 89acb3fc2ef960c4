// SchedulePublisher: a robot is sent its schedule when it would act differently on it, with a
// revision above every earlier one, across server lifetimes.
#include "server/booking/schedule_publisher.h"

#include <gtest/gtest.h>

namespace cobot::server {
namespace {

constexpr TimeMs kTolerance = kSecondMs;
constexpr TimeMs kStart = 1'767'603'600'000;

Task planned(TaskId id, TimeMs start, std::string destination = "7412") {
  Task t;
  t.id = id;
  t.type = TaskType::GoToLocation;
  t.destination = std::move(destination);
  t.robot = "cobot1";
  t.status = TaskStatus::Scheduled;
  t.planned_start = start;
  t.planned_end = start + 60'000;
  return t;
}

const std::vector<std::string> kRobots{"cobot1", "cobot2"};

TEST(SchedulePublisher, EveryRobotGetsItsFirstScheduleEvenAnEmptyOne) {
  SchedulePublisher publisher(kTolerance);
  publisher.restart(kStart);
  const auto sent = publisher.takeChanged(kRobots, {{"cobot1", {planned(1, kStart)}}}, kStart);
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0].robot, "cobot1");
  EXPECT_EQ(sent[0].tasks.size(), 1u);
  EXPECT_EQ(sent[1].robot, "cobot2");
  EXPECT_TRUE(sent[1].tasks.empty());
  EXPECT_EQ(sent[0].revision, kStart);
  EXPECT_EQ(sent[0].computed_at, kStart);
  EXPECT_EQ(publisher.revision("cobot1"), kStart);
  EXPECT_EQ(publisher.revision("cobot9"), 0);
}

TEST(SchedulePublisher, ASmallShiftIsNotSentAgainAnythingElseIs) {
  SchedulePublisher publisher(kTolerance);
  publisher.restart(kStart);
  publisher.takeChanged(kRobots, {{"cobot1", {planned(1, kStart)}}}, kStart);
  EXPECT_TRUE(publisher.takeChanged(kRobots, {{"cobot1", {planned(1, kStart + kTolerance - 1)}}}, kStart + 1).empty());

  auto moved = publisher.takeChanged(kRobots, {{"cobot1", {planned(1, kStart + kTolerance)}}}, kStart + 2);
  ASSERT_EQ(moved.size(), 1u);
  EXPECT_EQ(moved[0].revision, kStart + 1);
  auto other_field =
      publisher.takeChanged(kRobots, {{"cobot1", {planned(1, kStart + kTolerance, "7416")}}}, kStart + 3);
  ASSERT_EQ(other_field.size(), 1u);
  auto another_task = publisher.takeChanged(
      kRobots, {{"cobot1", {planned(1, kStart + kTolerance, "7416")}}, {"cobot2", {planned(2, kStart)}}}, kStart + 4);
  ASSERT_EQ(another_task.size(), 1u);
  EXPECT_EQ(another_task[0].robot, "cobot2");
  auto reordered = publisher.takeChanged(kRobots, {{"cobot1", {}}, {"cobot2", {planned(2, kStart)}}}, kStart + 5);
  ASSERT_EQ(reordered.size(), 1u);
  EXPECT_EQ(reordered[0].robot, "cobot1");
  EXPECT_EQ(reordered[0].revision, kStart + 3);
}

TEST(SchedulePublisher, AResentRobotGetsItsScheduleAgain) {
  SchedulePublisher publisher(kTolerance);
  publisher.restart(kStart);
  const std::map<std::string, std::vector<Task>> plan{{"cobot1", {planned(1, kStart)}}};
  publisher.takeChanged(kRobots, plan, kStart);
  publisher.resend("cobot2");
  const auto again = publisher.takeChanged(kRobots, plan, kStart + 1);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].robot, "cobot2");
  EXPECT_EQ(again[0].revision, kStart + 1);
}

TEST(SchedulePublisher, ANewLifetimeSendsEverythingAboveTheOldRevisions) {
  SchedulePublisher publisher(kTolerance);
  publisher.restart(kStart);
  const std::map<std::string, std::vector<Task>> plan{{"cobot1", {planned(1, kStart)}}};
  for (int i = 0; i < 5; ++i)
    publisher.takeChanged(kRobots, {{"cobot1", {planned(1, kStart + i * kMinuteMs)}}}, kStart);
  const std::int64_t before = publisher.revision("cobot1");
  // A restart a minute later: its revisions start at its own start time.
  publisher.restart(kStart + kMinuteMs);
  const auto sent = publisher.takeChanged(kRobots, plan, kStart + kMinuteMs);
  ASSERT_EQ(sent.size(), 2u) << "nothing counts as sent after a restart";
  EXPECT_GT(sent[0].revision, before);
  EXPECT_EQ(sent[1].revision, kStart + kMinuteMs);
}

TEST(SchedulePublisher, PlannedTimesMoveByTheToleranceOrAtLeastAMillisecond) {
  EXPECT_FALSE(plannedTimeMoved(100, 100, 0));
  EXPECT_TRUE(plannedTimeMoved(100, 101, 0));
  EXPECT_FALSE(plannedTimeMoved(100, 1099, 1000));
  EXPECT_TRUE(plannedTimeMoved(1100, 100, 1000));
}

}  // namespace
}  // namespace cobot::server
