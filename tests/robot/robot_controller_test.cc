// The robot's decisions in its pure core, without DDS or threads: status and command pacing,
// stale scans, set-pose (repeated, reused and refused), schedules, and the dialog's Speak
// button, speak gate, asks answered outside a dialog and the owner's hand-over. The server is
// an in-memory fake.
#include "robot/core/robot_controller.h"

#include "common/map.h"
#include "robot/core/self_measurement.h"
#include "robot/navigation/planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace cobot::robot {
namespace {

class FakeServer final : public ServerLink {
 public:
  dialog::BookResult book(const Task& task, dialog::BookingMode, const std::string&) override {
    booked.push_back(task);
    return {true, "", static_cast<TaskId>(100 + booked.size())};
  }
  dialog::CancelResult cancelCurrent(const std::string&, const std::string& requester, const std::string&) override {
    cancels.push_back(requester);
    return {dialog::CancelStatus::Cancelled, ""};
  }
  std::vector<Task> booked;
  std::vector<std::string> cancels;
};

const Map& officeMap() {
  static const Map map = std::get<Map>(loadMap(defaultMapPath()));
  return map;
}

Task task(TaskId id, TaskType type, const std::string& destination) {
  Task t;
  t.id = id;
  t.type = type;
  t.destination = destination;
  t.owner_name = "Ann Owner";
  t.window_end = kHourMs;
  return t;
}

bool says(const std::vector<Utterance>& lines, const std::string& part) {
  return std::any_of(lines.begin(), lines.end(),
                     [&](const Utterance& u) { return u.text.find(part) != std::string::npos; });
}

class RobotControllerTest : public ::testing::Test {
 protected:
  void make(RobotConfig config = {}) {
    config.id = "cobot1";
    config.start = officeMap().findPlace(start_place)->pose;
    controller_ = std::make_unique<RobotController>(oracle_, planner_, kb_, server_, config, now_);
  }
  ControlOutputs step(ControlInputs in = {}) {
    now_ += 50;
    in.odometry.push_back({odom_, now_});
    return controller_->step(now_, std::move(in));
  }
  std::vector<Utterance> hear(const std::string& text, bool press = false, const std::string& who = "ann",
                              std::int64_t utterance = 0) {
    Heard h{press, who, {}, utterance};
    if (!text.empty()) h.nbest.push_back({text, 1.0});
    return controller_->dialogStep(now_, {h});
  }
  // The texts of `lines`.
  static std::vector<std::string> texts(const std::vector<Utterance>& lines) {
    std::vector<std::string> out;
    for (const auto& u : lines) out.push_back(u.text);
    return out;
  }
  // Steps until the status says `mode` (or gives up after `steps`).
  std::optional<RobotStatus> stepUntil(RobotMode mode, int steps = 200) {
    for (int i = 0; i < steps; ++i)
      if (auto out = step(); out.status && out.status->mode == mode) return out.status;
    return std::nullopt;
  }
  localization::ScanData scan(TimeMs stamp) const {
    localization::ScanData s;
    s.stamp = stamp;
    s.angle_min = -1.0;
    s.angle_increment = 0.5;
    s.range_min = 0.1;
    s.range_max = 10.0;
    s.ranges = {2.0, 2.0, 2.0, 2.0, 2.0};
    return s;
  }

  std::string start_place = "7405";
  TravelOracle oracle_{officeMap()};
  navigation::GlobalPlanner planner_{officeMap()};
  dialog::KnowledgeBase kb_{officeMap()};
  FakeServer server_;
  TimeMs now_ = 1'000'000;
  Pose2 odom_;
  std::unique_ptr<RobotController> controller_;
};

TEST_F(RobotControllerTest, StatusOnEveryChangeElseEveryStatusPeriod) {
  make();
  auto first = step();
  ASSERT_TRUE(first.status);
  EXPECT_EQ(first.status->robot, "cobot1");
  EXPECT_EQ(first.status->mode, RobotMode::Idle);
  int sent = 0;
  for (int i = 0; i < 8; ++i) sent += step().status.has_value();  // 400 ms, nothing changes
  EXPECT_EQ(sent, 2);                                             // every 200 ms
  // A schedule changes the status at once.
  auto out = step({.schedules = {{"cobot1", now_, now_, {task(1, TaskType::GoToLocation, "7401")}}}});
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->schedule_revision, now_ - 50);
  EXPECT_EQ(out.status->current_task, 1);
  EXPECT_EQ(out.status->mode, RobotMode::Executing);
}

TEST_F(RobotControllerTest, ASchedulerFarAheadOfTheClockIsRefused) {
  make();
  step();
  const std::int64_t forged = now_ + executive::Executive::kMaxRevisionLead + 1000;
  auto out = step({.schedules = {{"cobot1", forged, now_, {task(1, TaskType::GoToLocation, "7401")}}}});
  for (int i = 0; i < 4 && !out.status; ++i) out = step();
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->schedule_revision, 0);
  EXPECT_EQ(out.status->current_task, 0);
}

TEST_F(RobotControllerTest, CommandsAtEveryStepWhenThePeriodIsZeroElseOnChangeAndEveryPeriod) {
  make();
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(step().command) << "step " << i;
  RobotConfig paced;
  paced.command_period = 200;
  make(paced);
  int sent = 0;
  for (int i = 0; i < 8; ++i) sent += step().command.has_value();  // standing still: unchanged
  EXPECT_EQ(sent, 2);
}

TEST_F(RobotControllerTest, AStaleScanIsDroppedWhenANewerOneCameButTheNewestIsAlwaysTaken) {
  make();
  step();
  const TimeMs next = now_ + 50;
  step({.scans = {scan(next - 500), scan(next - 400), scan(next - 10)}});
  auto stats = controller_->takeScanStats();
  EXPECT_EQ(stats.scans, 1);
  EXPECT_EQ(stats.dropped, 2);
  EXPECT_EQ(stats.late, 0);
  step({.scans = {scan(now_ + 50 - 300)}});  // stale, but the only one
  stats = controller_->takeScanStats();
  EXPECT_EQ(stats.scans, 2);
  EXPECT_EQ(stats.late, 1);
  EXPECT_EQ(stats.age_max, 300);
  EXPECT_EQ(controller_->takeScanStats().age_max, 0);  // maxima reset by the take
}

TEST_F(RobotControllerTest, SetPoseIsAppliedOnceRepeatedGetsTheSameReplyAndBadOnesAreRefused) {
  make();
  step();
  const Pose2 there = officeMap().findPlace("7401")->pose;
  const SetPoseRequest request{"cli", "r1", "cobot1", there, 0.0, 0.0};
  auto out = step({.set_pose = {request}});
  ASSERT_EQ(out.set_pose_replies.size(), 1u);
  const SetPoseReply reply = out.set_pose_replies.front();
  EXPECT_EQ(reply.status, ReplyStatus::Success) << reply.reason;
  EXPECT_NEAR(reply.pose.x, there.x, 1e-9);
  ASSERT_TRUE(stepUntil(RobotMode::Idle));

  odom_.x += 1.0;  // the robot moves on; the client resends its request
  step();
  out = step({.set_pose = {request}});
  ASSERT_EQ(out.set_pose_replies.size(), 1u);
  EXPECT_EQ(out.set_pose_replies.front(), reply);
  auto status = stepUntil(RobotMode::Idle);
  ASSERT_TRUE(status);
  EXPECT_NEAR(std::hypot(status->pose.x - there.x, status->pose.y - there.y), 1.0, 1e-6)
      << "a repeated request is not applied again";

  SetPoseRequest reused = request;
  reused.pose.x += 2.0;
  out = step({.set_pose = {reused}});
  ASSERT_EQ(out.set_pose_replies.size(), 1u);
  EXPECT_EQ(out.set_pose_replies.front().status, ReplyStatus::Invalid);
  EXPECT_NE(out.set_pose_replies.front().reason.find("reused"), std::string::npos);

  const SetPoseRequest off_map{"cli", "r2", "cobot1", {1e6, 0.0, 0.0}, 0.0, 0.0};
  const SetPoseRequest nan{"cli", "r3", "cobot1", {std::nan(""), 0.0, 0.0}, 0.0, 0.0};
  out = step({.set_pose = {off_map, nan}});
  ASSERT_EQ(out.set_pose_replies.size(), 2u);
  for (const auto& r : out.set_pose_replies) {
    EXPECT_EQ(r.status, ReplyStatus::Invalid);
    EXPECT_FALSE(r.reason.empty());
  }
}

TEST_F(RobotControllerTest, SpeakStartsADialogTheRobotStopsForAndTheGateHoldsRepeatedPresses) {
  make();
  step();
  auto said = hear("", true);
  EXPECT_TRUE(says(said, "Hello, what can I do for you?"));
  auto status = stepUntil(RobotMode::InDialog, 3);
  ASSERT_TRUE(status);
  auto out = step();
  ASSERT_TRUE(out.command);
  EXPECT_EQ(*out.command, navigation::Twist{});
  EXPECT_TRUE(hear("", true).empty()) << "a second press at once is ignored";
  said = hear("what are you doing");
  EXPECT_TRUE(says(said, "I am free")) << (said.empty() ? "" : said.front().text);
}

TEST_F(RobotControllerTest, AYesOutsideADialogAnswersTheRobotsAskAndTheTaskCompletes) {
  make();  // at 7405, sent to 7405: it has arrived at once and asks
  step({.schedules = {{"cobot1", now_, now_, {task(7, TaskType::GoToLocation, "7405")}}}});
  std::vector<Utterance> asked;
  for (int i = 0; i < 200 && !says(asked, "Is this where you wanted me to be?"); ++i) asked = step().say;
  ASSERT_TRUE(says(asked, "Is this where you wanted me to be?"));
  const auto said = hear("yes");
  EXPECT_TRUE(says(said, "Thank you."));
  bool completed = false;
  for (int i = 0; i < 5 && !completed; ++i)
    for (const auto& e : step().events) completed = completed || (e.task_id == 7 && e.kind == TaskEventKind::Completed);
  EXPECT_TRUE(completed);
}

TEST_F(RobotControllerTest, EachReplyNamesItsSpeakerAndUtteranceAndEndsOnAMarkedLine) {
  make();
  step();
  auto said = hear("go to room 7412", false, "ann", 41);
  ASSERT_EQ(texts(said), (std::vector<std::string>{"May I have your name?"}));
  EXPECT_EQ(said[0].to, "ann");
  EXPECT_EQ(said[0].in_reply_to, 41);
  EXPECT_TRUE(said[0].reply_complete);
  said = hear("Ann Owner", false, "ann", 42);
  ASSERT_EQ(said.size(), 2u) << "the booking and 'anything else'";
  EXPECT_EQ(said[0].in_reply_to, 42);
  EXPECT_FALSE(said[0].reply_complete);
  EXPECT_TRUE(said[1].reply_complete);
  ASSERT_EQ(server_.booked.size(), 1u);
  EXPECT_EQ(server_.booked[0].owner_name, "Ann Owner");
  // A press the gate ignores still closes its reply, with an empty line.
  hear("", true, "ann", 43);
  said = hear("", true, "ann", 44);
  ASSERT_EQ(said.size(), 1u);
  EXPECT_EQ(said[0].text, "");
  EXPECT_TRUE(said[0].reply_complete);
  EXPECT_EQ(said[0].in_reply_to, 44);
}

TEST_F(RobotControllerTest, AConversationBelongsToItsSpeakerUntilItEnds) {
  make();
  step();
  EXPECT_TRUE(says(hear("", true, "ann", 1), "Hello, what can I do for you?"));
  // Bob's press and words do not take Ann's conversation over.
  auto said = hear("", true, "bob", 1);
  EXPECT_TRUE(says(said, "talking with someone else")) << (said.empty() ? "" : said.front().text);
  EXPECT_EQ(said.front().to, "bob");
  said = hear("cancel your task", false, "bob", 2);
  EXPECT_TRUE(says(said, "talking with someone else"));
  EXPECT_TRUE(server_.cancels.empty());
  // Ann goes on where she was.
  said = hear("what are you doing", false, "ann", 2);
  EXPECT_TRUE(says(said, "I am free"));
  EXPECT_EQ(said.front().to, "ann");
  said = hear("no thanks", false, "ann", 3);
  ASSERT_FALSE(said.empty());
  EXPECT_TRUE(said.back().end_of_dialog);
  // Her conversation over, Bob is heard (his own press, past the speak gate's overall pause).
  now_ += 5 * kSecondMs;
  said = hear("", true, "bob", 3);
  EXPECT_TRUE(says(said, "Hello, what can I do for you?"));
  // And a conversation that times out frees the robot too.
  for (int i = 0; i < 10; ++i) {
    now_ += 30 * kSecondMs;
    controller_->dialogStep(now_, {});
  }
  now_ += 5 * kSecondMs;
  EXPECT_TRUE(says(hear("", true, "ann", 4), "Hello, what can I do for you?"));
}

TEST(SelfMeasurement, TheLineReadsBackAndACutOffOneIsNone) {
  const SelfMeasurement m{"cobot1", 123456, 2000, 3, 60, 500, 2, 1, 80, 812.5, 4.25};
  const std::string line = "12:00:00.000 [cobot-robot cobot1] info " + m.format();
  const auto back = parseSelfMeasurement(line);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->robot, "cobot1");
  EXPECT_EQ(back->fleet_ms, 123456);
  EXPECT_EQ(back->ticks, 2000);
  EXPECT_EQ(back->late_ticks, 3);
  EXPECT_EQ(back->tick_late_max_ms, 60);
  EXPECT_EQ(back->scans, 500);
  EXPECT_EQ(back->late_scans, 2);
  EXPECT_EQ(back->dropped_scans, 1);
  EXPECT_EQ(back->scan_age_max_ms, 80);
  EXPECT_DOUBLE_EQ(back->scan_cpu_ms, 812.5);
  EXPECT_DOUBLE_EQ(back->scan_cpu_max_ms, 4.25);
  EXPECT_FALSE(parseSelfMeasurement(line.substr(0, line.size() - 20)));
  EXPECT_FALSE(parseSelfMeasurement("no measurement here"));
  EXPECT_FALSE(parseSelfMeasurement("self-measurement robot=cobot1 fleet_ms=12x"));
}

}  // namespace
}  // namespace cobot::robot
