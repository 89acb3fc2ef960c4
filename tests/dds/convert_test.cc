#include "common/dds/convert.h"

#include "common/dds/node.h"

#include <gtest/gtest.h>

namespace cobot::dds {
namespace {

Task fullTask() {
  Task t;
  t.id = 42;
  t.type = TaskType::MultiObjectDeliver;
  t.start_location = "7401";
  t.destination = "7405";
  t.window_start = 1'800'000'000'000;
  t.window_end = 1'800'000'600'000;
  t.object = "stapler";
  t.owner_name = "Zoë";
  t.owner_email = "zoe@example.org";
  t.message = "line one\nline two";
  t.stops = {{"kitchen", StopAction::Pickup, "coffee"}, {"7412", StopAction::Dropoff, "coffee"}};
  t.priority = 7;
  t.status = TaskStatus::Active;
  t.robot = "cobot2";
  t.planned_start = 1'800'000'100'000;
  t.planned_end = 1'800'000'200'000;
  return t;
}

template <typename Wire, typename Core>
void expectRoundTrip(const Core& core) {
  const Wire wire = toWire<Wire>(core);
  EXPECT_EQ(fromWire<Core>(wire), core);
}

TEST(Convert, TaskRoundTrip) { expectRoundTrip<msg::TaskDescriptor>(fullTask()); }

TEST(Convert, BookingRoundTrips) {
  expectRoundTrip<msg::BookingRequest>(BookingRequest{"cli", "r1", BookingMode::AfterCurrent, "cobot1", fullTask()});
  expectRoundTrip<msg::BookingReply>(BookingReply{"cli", "r1", ReplyStatus::Infeasible, "conflicts with 3", "end_time", 9,
                                                  "cobot1", 100, 200, 300, true, ""});
  expectRoundTrip<msg::BookingReply>(BookingReply{"cli", "r1", ReplyStatus::Infeasible, "conflicts with 3", "", 0,
                                                  "", 0, 0, 0, false, "no start on the candidate grid up to ... fits"});
  expectRoundTrip<msg::CancelRequest>(CancelRequest{"cli", "r2", 0, "cobot1", "Adam"});
  expectRoundTrip<msg::CancelReply>(CancelReply{"cli", "r2", ReplyStatus::Unauthorized, "not the owner", 5, "Eve"});
  expectRoundTrip<msg::QueryRequest>(QueryRequest{"cli", "r3", QueryKind::Tasks, "cobot1", "pending"});
  QueryReply q{"cli", "r3", ReplyStatus::Success, "", "server", 77, {fullTask(), fullTask()},
               {{"Adam", "adam@example.org", false}, {"Root", "root@example.org", true}}};
  expectRoundTrip<msg::QueryReply>(q);
}

TEST(Convert, FleetRoundTrips) {
  expectRoundTrip<msg::RobotSchedule>(RobotSchedule{"cobot1", 12, 1000, {fullTask()}});
  RobotStatus s;
  s.robot = "cobot1";
  s.stamp = 5;
  s.pose = {1.5, -2.25, 0.5};
  s.pose_confidence = 0.9;
  s.mode = RobotMode::Blocked;
  s.current_task = 42;
  s.current_task_type = TaskType::DeliverObject;
  s.current_action = "navigate";
  s.destination = "7405";
  s.eta = 99;
  s.objects_carried = {"stapler"};
  s.schedule_revision = 3;
  expectRoundTrip<msg::RobotStatus>(s);
  expectRoundTrip<msg::TaskEvent>(TaskEvent{"cobot1", 42, TaskEventKind::Failed, 2, "ask", "timed out", 77});
}

TEST(Convert, SetPoseRoundTrips) {
  expectRoundTrip<msg::SetPoseRequest>(SetPoseRequest{"cli", "r4", "cobot2", {18.5, 21.2, 1.5707963}, 0.25, 0.1});
  expectRoundTrip<msg::SetPoseReply>(
      SetPoseReply{"cli", "r4", "cobot2", ReplyStatus::Invalid, "x = 80 m is off the map", {-3.0, 4.5, -0.75}});
}

TEST(Convert, OverlongKeysAreRejectedNotTruncated) {
  RobotSchedule s;
  s.robot = std::string(65, 'r');
  msg::RobotSchedule wire;
  EXPECT_THROW(convert(s, wire), DdsError);
}

TEST(Convert, UnknownWireEnumsDoNotBecomeValidValues) {
  msg::TaskDescriptor wire = toWire<msg::TaskDescriptor>(fullTask());
  wire.task_type(static_cast<msg::TaskType>(99));
  wire.status(static_cast<msg::TaskStatus>(99));
  const Task t = fromWire<Task>(wire);
  EXPECT_EQ(static_cast<int>(t.type), 99);  // validateTask reports it as unknown
  EXPECT_EQ(t.status, TaskStatus::Pending);
}

}  // namespace
}  // namespace cobot::dds
