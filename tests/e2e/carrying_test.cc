// A robot carrying an object is not preempted: once the DeliverObject's load is on board, a
// `now` booking on that robot is INFEASIBLE with the reason, while the same task booked
// after the current one is accepted and done after the delivery.
#include "tests/e2e/fleet_harness.h"

namespace cobot::e2e {
namespace {

Task task(TaskType type, std::string start, std::string destination, std::string object = {}) {
  Task t = windowTask(type, std::move(destination), "Mehdi Samadi", "mehdi@example.org");
  t.start_location = std::move(start);
  t.object = std::move(object);
  return t;
}

TEST(EndToEnd, CarryingRobotIsNotPreempted) {
  Fleet fleet({.robots = {{"cobot1", "lobby"}, {"cobot2", "7441"}}, .rate = 10});
  ASSERT_TRUE(fleet.ready()) << fleet.logs();

  const auto delivery =
      fleet.book(task(TaskType::DeliverObject, "7443", "7410", "paper"), BookingMode::AfterCurrent, "cobot2");
  ASSERT_TRUE(delivery && delivery->status == ReplyStatus::Success) << (delivery ? delivery->reason : "no reply");
  ASSERT_TRUE(fleet.until(
      [&] {
        const auto s = fleet.latestStatus("cobot2");
        return s && s->current_task == delivery->task_id && !s->objects_carried.empty();
      },
      5 * kMinuteMs))
      << fleet.logs();
  // The server follows the same status topic: give it a sim second to have seen the load.
  const TimeMs loaded_at = fleet.simNow();
  fleet.until([&] { return fleet.simNow() > loaded_at + kSecondMs; }, 10 * kMinuteMs);

  const auto now = fleet.book(task(TaskType::GoToLocation, "", "7405"), BookingMode::Now, "cobot2");
  ASSERT_TRUE(now) << "no reply";
  EXPECT_EQ(now->status, ReplyStatus::Infeasible);
  EXPECT_NE(now->reason.find("carrying"), std::string::npos) << now->reason;

  const auto later = fleet.book(task(TaskType::GoToLocation, "", "7405"), BookingMode::AfterCurrent, "cobot2");
  ASSERT_TRUE(later && later->status == ReplyStatus::Success) << (later ? later->reason : "no reply");
  EXPECT_EQ(fleet.finished(delivery->task_id, 15 * kMinuteMs), TaskStatus::Completed) << fleet.logs();
  EXPECT_EQ(fleet.finished(later->task_id, 18 * kMinuteMs), TaskStatus::Completed) << fleet.logs();

  const auto d = fleet.storedEvents(delivery->task_id), l = fleet.storedEvents(later->task_id);
  const auto kd = kinds(d);
  EXPECT_EQ(std::find(kd.begin(), kd.end(), "preempted"), kd.end()) << ::testing::PrintToString(kd);
  ASSERT_FALSE(d.empty());
  ASSERT_FALSE(l.empty());
  EXPECT_EQ(l.back().kind, "completed");
  for (const auto& e : l) {
    if (e.kind == "started") {
      EXPECT_GE(e.time, d.back().time) << "started only after the delivery ended";
    }
  }
  const auto done = fleet.task(later->task_id);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->robot, "cobot2");
}

}  // namespace
}  // namespace cobot::e2e
