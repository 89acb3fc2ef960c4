// The boundary check of every wire type (common/dds/validate.h): a sample the fleet sends
// passes; each kind of bad input a reader could be sent -- NaN and infinities in poses,
// velocities, odometry, scans and confidences, strings and sequences past the limits, UTF-8 the
// JSON writer rejects, control characters, enums out of range, times beyond the sane range -- is
// refused with the field it is in and why.
#include "common/dds/validate.h"

#include "common/dds/convert.h"
#include "common/dds/limits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace cobot::dds {
namespace {

constexpr TimeMs kT0 = 1'800'000'000'000;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Expects `sample` refused at `field` with a reason containing `why`.
template <typename T>
void expectRefused(const T& sample, const std::string& field, const std::string& why) {
  const auto error = validate(sample);
  ASSERT_TRUE(error) << "accepted; expected a refusal at " << field;
  EXPECT_EQ(error->field, field) << error->message();
  EXPECT_NE(error->reason.find(why), std::string::npos) << error->message();
}

msg::TaskDescriptor goodTask() {
  Task t;
  t.id = 7;
  t.type = TaskType::MultiObjectDeliver;
  t.window_start = kT0;
  t.window_end = kT0 + kHourMs;
  t.owner_name = "Zo\xC3\xAB M\xC3\xBCller";
  t.owner_email = "zoe@example.org";
  t.message = "line one\nline two\tend";
  t.stops = {{"7401", StopAction::Pickup, "coffee"}, {"7405", StopAction::Dropoff, "coffee"}};
  t.robot = "cobot1";
  t.planned_start = kT0 + 1000;
  t.planned_end = kT0 + 2000;
  return toWire<msg::TaskDescriptor>(t);
}

msg::BookingRequest goodBooking() {
  msg::BookingRequest b;
  b.client_id("cobotctl-host-123-1");
  b.request_id("cobotctl-host-123-1-1");
  b.mode(msg::BOOK_WINDOW);
  b.task(goodTask());
  return b;
}

msg::RobotStatus goodStatus() {
  RobotStatus s{.robot = "cobot1",
                .stamp = kT0,
                .pose = {18.5, 21.2, 1.5},
                .pose_confidence = 1.0,
                .mode = RobotMode::Executing,
                .current_task = 3,
                .current_action = "navigate",
                .destination = "7405",
                .eta = kT0 + kMinuteMs,
                .objects_carried = {"coffee"},
                .schedule_revision = 4};
  return toWire<msg::RobotStatus>(s);
}

msg::LaserScan goodScan() {
  msg::LaserScan s;
  s.robot_id() = "cobot1";
  s.stamp_ms(kT0);
  s.angle_min(-1.57f);
  s.angle_increment(0.0175f);
  s.range_min(0.05f);
  s.range_max(10.0f);
  std::vector<float> ranges(181, 3.0f);
  ranges[5] = std::numeric_limits<float>::infinity();  // no return (REP 117), as the simulator sends it
  ranges[6] = 25.0f;                                   // beyond range_max: no return too
  s.ranges(ranges);
  return s;
}

msg::Odometry goodOdometry() {
  msg::Odometry o;
  o.robot_id() = "cobot1";
  o.stamp_ms(kT0);
  o.pose().x(1.0);
  o.vx(0.5);
  o.omega(-0.3);
  return o;
}

msg::DialogInput goodDialog() {
  msg::DialogInput d;
  d.robot_id() = "cobot1";
  d.speaker_id("passerby-1");
  d.stamp_ms(kT0);
  d.speak_button(true);
  d.text("what are you doing");
  msg::SpeechHypothesis h;
  h.text("what are you doing");
  h.confidence(0.8);
  d.alternatives({h});
  return d;
}

TEST(Validate, WhatTheFleetSendsPasses) {
  EXPECT_EQ(validate(goodBooking()), std::nullopt);
  EXPECT_EQ(validate(goodStatus()), std::nullopt);
  EXPECT_EQ(validate(goodScan()), std::nullopt);
  EXPECT_EQ(validate(goodOdometry()), std::nullopt);
  EXPECT_EQ(validate(goodDialog()), std::nullopt);
  RobotSchedule schedule{"cobot1", 3, kT0, {fromWire<Task>(goodTask())}};
  EXPECT_EQ(validate(toWire<msg::RobotSchedule>(schedule)), std::nullopt);
  EXPECT_EQ(validate(toWire<msg::TaskEvent>(TaskEvent{"cobot1", 3, TaskEventKind::Completed, 2, "ask", "done", kT0})),
            std::nullopt);
  EXPECT_EQ(validate(toWire<msg::CancelRequest>(CancelRequest{"c", "r", "", 3, "cobot1", "Ann"})), std::nullopt);
  EXPECT_EQ(validate(toWire<msg::QueryRequest>(QueryRequest{"c", "r", "", QueryKind::Tasks, "cobot1", "pending"})),
            std::nullopt);
  QueryReply reply{"c",
                   "r",
                   ReplyStatus::Success,
                   "",
                   "cobot-server",
                   kT0,
                   {fromWire<Task>(goodTask())},
                   {{"Ann", "ann@example.org", true}}};
  EXPECT_EQ(validate(toWire<msg::QueryReply>(reply)), std::nullopt);
  EXPECT_EQ(validate(toWire<msg::SetPoseRequest>(SetPoseRequest{"c", "r", "cobot1", {1, 2, 3}, 0.5, 0.1})),
            std::nullopt);
  msg::SimClock clock;
  clock.sim_time_ms(kT0);
  clock.rate(20.0);
  EXPECT_EQ(validate(clock), std::nullopt);
  msg::SimClock unset;  // a clock not started yet: time 0, rate 0
  EXPECT_EQ(validate(unset), std::nullopt);
}

TEST(Validate, NotANumberOrInfiniteIsRefusedWhereverARobotOrTheServerReadsIt) {
  for (double bad : {kNaN, kInf, -kInf}) {
    auto status = goodStatus();
    status.pose().x(bad);
    expectRefused(status, "pose.x", "not a finite number");
    status = goodStatus();
    status.pose().theta(bad);
    expectRefused(status, "pose.theta", "not a finite number");
    status = goodStatus();
    status.pose_confidence(bad);
    expectRefused(status, "pose_confidence", "not a finite number");

    auto odometry = goodOdometry();
    odometry.pose().y(bad);
    expectRefused(odometry, "pose.y", "not a finite number");
    for (auto [field, set] : std::initializer_list<std::pair<std::string, std::function<void(msg::Odometry&)>>>{
             {"vx", [&](msg::Odometry& o) { o.vx(bad); }},
             {"vy", [&](msg::Odometry& o) { o.vy(bad); }},
             {"omega", [&](msg::Odometry& o) { o.omega(bad); }}}) {
      odometry = goodOdometry();
      set(odometry);
      expectRefused(odometry, field, "not a finite number");
    }
    msg::VelocityCommand command;
    command.robot_id() = "cobot1";
    command.omega(bad);
    expectRefused(command, "omega", "not a finite number");

    auto scan = goodScan();
    scan.angle_increment(static_cast<float>(bad));
    expectRefused(scan, "angle_increment", "not a finite number");
    scan = goodScan();
    scan.range_max(static_cast<float>(bad));
    expectRefused(scan, "range_max", "not a finite number");

    auto dialog = goodDialog();
    dialog.alternatives()[0].confidence(bad);
    expectRefused(dialog, "alternatives[0].confidence", "not a finite number");

    msg::SimClock clock;
    clock.sim_time_ms(kT0);
    clock.rate(bad);
    expectRefused(clock, "rate", "not a finite number");

    SetPoseReply answer{"c", "r", "cobot1", ReplyStatus::Success, "", {bad, 0, 0}};
    expectRefused(toWire<msg::SetPoseReply>(answer), "pose.x", "not a finite number");
  }
  // A range that is not a number, or negative, or -inf, means nothing; +inf is no return.
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::infinity(), -1.0f}) {
    auto scan = goodScan();
    scan.ranges()[42] = bad;
    expectRefused(scan, "ranges[42]", "not a range");
  }
  // Finite but absurd values are refused as out of range.
  auto status = goodStatus();
  status.pose_confidence(1.5);
  expectRefused(status, "pose_confidence", "out of range");
  auto odometry = goodOdometry();
  odometry.vx(1e6);
  expectRefused(odometry, "vx", "out of range");
  status = goodStatus();
  status.pose().y(-1e300);
  expectRefused(status, "pose.y", "out of range");
  auto scan = goodScan();
  scan.range_max(0.01f);
  expectRefused(scan, "range_max", "not above range_min");
  scan = goodScan();
  scan.angle_increment(0.0f);
  expectRefused(scan, "angle_increment", "zero");
}

TEST(Validate, StringsAndSequencesOfAnySizeAreBoundedOnEveryTopic) {
  using namespace limits;
  auto booking = goodBooking();
  booking.task().owner_name(std::string(kMaxName + 1, 'a'));
  expectRefused(booking, "task.owner_name", "too long: 129 bytes, at most 128");
  booking = goodBooking();
  booking.client_id(std::string(1 << 20, 'c'));
  expectRefused(booking, "client_id", "too long");
  booking = goodBooking();
  booking.task().stops().resize(kMaxStops + 1);
  expectRefused(booking, "task.stops", "too many: 13, at most 12");
  booking = goodBooking();
  booking.task().stops()[1].object_name(std::string(5000, 'x'));
  expectRefused(booking, "task.stops[1].object_name", "too long");

  auto scan = goodScan();
  scan.ranges().resize(kMaxScanBeams + 1, 1.0f);
  expectRefused(scan, "ranges", "too many");
  auto dialog = goodDialog();
  dialog.alternatives().resize(kMaxAlternatives + 1);
  expectRefused(dialog, "alternatives", "too many");
  dialog = goodDialog();
  dialog.text(std::string(kMaxSpeech + 1, 'w'));
  expectRefused(dialog, "text", "too long");
  auto status = goodStatus();
  status.objects_carried().assign(kMaxObjectsCarried + 1, "cup");
  expectRefused(status, "objects_carried", "too many");
  RobotSchedule schedule{"cobot1", 3, kT0, std::vector<Task>(kMaxTasksPerSchedule + 1, fromWire<Task>(goodTask()))};
  expectRefused(toWire<msg::RobotSchedule>(schedule), "tasks", "too many: 501, at most 500");
  TaskEvent event{"cobot1", 3, TaskEventKind::Failed, 0, "navigate", std::string(kMaxReason + 1, 'd'), kT0};
  expectRefused(toWire<msg::TaskEvent>(event), "detail", "too long");
  expectRefused(toWire<msg::SetPoseRequest>(SetPoseRequest{"c", std::string(kMaxRequestId + 1, 'r'), "cobot1"}),
                "request_id", "too long");
}

TEST(Validate, TextTheJsonWriterWouldRejectAndControlCharactersAreRefused) {
  for (const std::string bad : {"\xC0\xAF", "\xE0\x80\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80", "\xE2\x82"}) {
    auto booking = goodBooking();
    booking.task().owner_name("Ann " + bad);
    expectRefused(booking, "task.owner_name", "not valid UTF-8 at byte 4");
    auto dialog = goodDialog();
    dialog.speaker_id(bad);
    expectRefused(dialog, "speaker_id", "not valid UTF-8 at byte 0");
    auto status = goodStatus();
    status.current_action(bad);
    expectRefused(status, "current_action", "not valid UTF-8");
  }
  auto booking = goodBooking();
  booking.task().destination(std::string("7405\x1b[2J", 8));
  expectRefused(booking, "task.destination", "control character at byte 4");
  booking = goodBooking();
  booking.task().owner_name(std::string("Ann\0Lee", 7));
  expectRefused(booking, "task.owner_name", "control character at byte 3");
  // Free texts may hold newlines and tabs (goodTask's message does), nothing else.
  booking = goodBooking();
  booking.task().message("a\rb");
  expectRefused(booking, "task.message", "control character");
}

TEST(Validate, EnumsOutOfRangeIdsAndTimesAreRefused) {
  auto booking = goodBooking();
  booking.mode(static_cast<msg::BookingMode>(7));
  expectRefused(booking, "mode", "unknown value 7");
  booking = goodBooking();
  booking.task().task_type(static_cast<msg::TaskType>(0xFFFFFFFFu));
  expectRefused(booking, "task.task_type", "unknown value");
  booking = goodBooking();
  booking.task().stops()[0].action(static_cast<msg::StopAction>(2));
  expectRefused(booking, "task.stops[0].action", "unknown value 2");
  auto status = goodStatus();
  status.mode(static_cast<msg::RobotMode>(6));
  expectRefused(status, "mode", "unknown value 6");
  msg::TaskEvent event = toWire<msg::TaskEvent>(TaskEvent{"cobot1", 3, TaskEventKind::Completed, 0, "", "", kT0});
  event.kind(static_cast<msg::TaskEventKind>(99));
  expectRefused(event, "kind", "unknown value 99");

  booking = goodBooking();
  booking.task().end_time_ms(std::numeric_limits<std::int64_t>::max());
  expectRefused(booking, "task.end_time_ms", "out of range");
  booking = goodBooking();
  booking.task().start_time_ms(-5);
  expectRefused(booking, "task.start_time_ms", "out of range");
  status = goodStatus();
  status.eta_ms(kLatestTime);
  expectRefused(status, "eta_ms", "out of range");
  event = toWire<msg::TaskEvent>(TaskEvent{"cobot1", 0, TaskEventKind::Completed, 0, "", "", kT0});
  expectRefused(event, "task_id", "out of range");
  event = toWire<msg::TaskEvent>(TaskEvent{"", 3, TaskEventKind::Completed, 0, "", "", kT0});
  expectRefused(event, "robot_id", "empty");
  status = goodStatus();
  status.robot_id() = "";
  expectRefused(status, "robot_id", "empty");
  // A schedule's tasks were booked: they have ids and windows.
  RobotSchedule schedule{"cobot1", 3, kT0, {fromWire<Task>(goodTask())}};
  schedule.tasks[0].id = 0;
  expectRefused(toWire<msg::RobotSchedule>(schedule), "tasks[0].id", "out of range");
  // Utterance numbers are never negative; a reply's speaker is bounded as a speaker.
  auto dialog = goodDialog();
  dialog.utterance_id(-1);
  expectRefused(dialog, "utterance_id", "out of range");
  msg::DialogOutput said;
  said.robot_id() = "cobot1";
  said.in_reply_to(-3);
  expectRefused(said, "in_reply_to", "out of range");
  said.in_reply_to(3);
  said.speaker_id(std::string(1000, 'x'));
  expectRefused(said, "speaker_id", "");
}

TEST(Validate, ARefusalIsCountedAndTheSampleNamed) {
  std::atomic<std::uint64_t> refused{0};
  auto scan = goodScan();
  EXPECT_EQ(admit(scan, "test/scan", refused), std::nullopt);
  scan.ranges()[0] = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 1000; ++i) EXPECT_TRUE(admit(scan, "test/scan", refused));  // logged a few times only
  EXPECT_EQ(refused.load(), 1000u);
}

}  // namespace
}  // namespace cobot::dds
