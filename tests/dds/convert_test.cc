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

const std::string kToken = "cbt1_0123456789abcdef_0000000000000000000000000000000000000000000000000000000000000000";

template <typename Wire, typename Core>
void expectRoundTrip(const Core& core) {
  const Wire wire = toWire<Wire>(core);
  EXPECT_EQ(fromWire<Core>(wire), core);
}

TEST(Convert, TaskRoundTrip) { expectRoundTrip<msg::TaskDescriptor>(fullTask()); }

TEST(Convert, BookingRoundTrips) {
  expectRoundTrip<msg::BookingRequest>(
      BookingRequest{"cli", "r1", kToken, BookingMode::AfterCurrent, "cobot1", fullTask()});
  expectRoundTrip<msg::BookingReply>(BookingReply{"cli", "r1", ReplyStatus::Infeasible, "conflicts with 3", "end_time",
                                                  9, "cobot1", 100, 200, 300, true, ""});
  expectRoundTrip<msg::BookingReply>(BookingReply{"cli", "r1", ReplyStatus::Infeasible, "conflicts with 3", "", 0, "",
                                                  0, 0, 0, false, "no start on the candidate grid up to ... fits"});
  expectRoundTrip<msg::CancelRequest>(CancelRequest{"cli", "r2", kToken, 0, "cobot1", "Adam", "2468"});
  expectRoundTrip<msg::CancelReply>(
      CancelReply{"cli", "r2", ReplyStatus::Unauthorized, "a PIN is needed", "pin", 5, "Eve"});
  expectRoundTrip<msg::QueryRequest>(QueryRequest{"cli", "r3", kToken, QueryKind::Tasks, "cobot1", "pending"});
  QueryReply q{"cli",
               "r3",
               ReplyStatus::Success,
               "",
               "server",
               77,
               {fullTask(), fullTask()},
               {{"Adam", "adam@example.org", false}, {"Root", "root@example.org", true}}};
  expectRoundTrip<msg::QueryReply>(q);
}

TEST(Convert, AccountRoundTrips) {
  expectRoundTrip<msg::SessionRequest>(SessionRequest{"cli", "r5", SessionOp::Login, "Zoë", "pass word\t1", ""});
  expectRoundTrip<msg::SessionRequest>(SessionRequest{"cli", "r6", SessionOp::Logout, "", "", kToken});
  expectRoundTrip<msg::SessionReply>(
      SessionReply{"cli", "r5", ReplyStatus::Success, "", "", kToken, "Zoë", true, 1'800'000'000'000});
  expectRoundTrip<msg::UserRequest>(
      UserRequest{"cli", "r7", kToken, UserOp::Pin, "Adam", "adam@example.org", true, "2468"});
  expectRoundTrip<msg::UserReply>(UserReply{"cli", "r7", ReplyStatus::Invalid, "a PIN is 4 to 12 digits", "secret"});
  expectRoundTrip<msg::AuditRequest>(AuditRequest{"cli", "r8", kToken, 1'800'000'000'000});
  expectRoundTrip<msg::AuditReply>(AuditReply{"cli",
                                              "r8",
                                              ReplyStatus::Success,
                                              "",
                                              {{1, 100, "cancel", "Adam", "cli", "cobot1", "task 3"},
                                               {2, 200, "login-failed", "Eve", "cli-2", "", "wrong password"}},
                                              true});
}

// Where a request came from is the adapter's to say: nothing on the wire sets it, and a
// converted request never keeps what its target held.
template <typename Wire, typename Core>
void expectNoOriginFromTheWire() {
  Core sent;
  sent.client_id = "cli";
  Core stale;
  stale.identity = "stale";
  stale.via_robot = "cobot1";
  convert(toWire<Wire>(sent), stale);
  EXPECT_EQ(stale.client_id, "cli");
  EXPECT_EQ(stale.identity, "");
  EXPECT_EQ(stale.via_robot, "");
}

TEST(Convert, IdentityAndViaRobotNeverComeFromTheWire) {
  expectNoOriginFromTheWire<msg::BookingRequest, BookingRequest>();
  expectNoOriginFromTheWire<msg::CancelRequest, CancelRequest>();
  expectNoOriginFromTheWire<msg::QueryRequest, QueryRequest>();
  expectNoOriginFromTheWire<msg::SessionRequest, SessionRequest>();
  expectNoOriginFromTheWire<msg::UserRequest, UserRequest>();
  expectNoOriginFromTheWire<msg::AuditRequest, AuditRequest>();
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
