// A `now` booking preempts a GoToLocation under way: the robot does the new task first, then
// the interrupted one resumes (its navigation replanned from where the robot stands) and
// completes; the database records the preemption and the second start.
#include "tests/e2e/fleet_harness.h"

namespace cobot::e2e {
namespace {

Task goTo(std::string destination) {
  return windowTask(TaskType::GoToLocation, std::move(destination), "Ana Lima", "ana@example.org");
}

TEST(EndToEnd, NowBookingPreemptsGoToWhichResumes) {
  Fleet fleet({.robots = {{"cobot1", "lobby"}, {"cobot2", "7441"}}, .rate = 10});
  ASSERT_TRUE(fleet.ready()) << fleet.logs();

  const auto first = fleet.book(goTo("7431"), BookingMode::AfterCurrent, "cobot1");
  ASSERT_TRUE(first && first->status == ReplyStatus::Success) << (first ? first->reason : "no reply");
  // Under way: the robot reports the task and is moving.
  ASSERT_TRUE(fleet.until(
      [&] {
        const auto s = fleet.latestStatus("cobot1");
        return s && s->current_task == first->task_id && s->mode == RobotMode::Executing && s->eta > 0;
      },
      2 * kMinuteMs))
      << fleet.logs();

  const auto second = fleet.book(goTo("7415"), BookingMode::Now, "cobot1");
  ASSERT_TRUE(second && second->status == ReplyStatus::Success) << (second ? second->reason : "no reply");
  EXPECT_EQ(fleet.finished(second->task_id, 15 * kMinuteMs), TaskStatus::Completed) << fleet.logs();
  EXPECT_EQ(fleet.finished(first->task_id, 15 * kMinuteMs), TaskStatus::Completed) << fleet.logs();

  const auto a = fleet.storedEvents(first->task_id), b = fleet.storedEvents(second->task_id);
  const auto ka = kinds(a);
  ASSERT_FALSE(ka.empty());
  const auto preempted = std::find(ka.begin(), ka.end(), "preempted");
  ASSERT_NE(preempted, ka.end()) << ::testing::PrintToString(ka);
  EXPECT_NE(std::find(preempted, ka.end(), "started"), ka.end()) << "resumed after the preemption";
  EXPECT_EQ(ka.back(), "completed");
  ASSERT_FALSE(b.empty());
  EXPECT_EQ(b.back().kind, "completed");
  EXPECT_LT(b.back().time, a.back().time) << "the `now` task is done first";
  for (const auto& e : a) EXPECT_TRUE(e.robot.empty() || e.robot == "cobot1") << e.kind << " " << e.robot;
}

}  // namespace
}  // namespace cobot::e2e
