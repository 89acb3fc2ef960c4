// The scenario executor against a small world and a fake fleet: actions happen at their sim
// times with windows on the fleet clock, facts decide the expectations, refusals are reported.
#include "sim/scenario/executor.h"

#include <gtest/gtest.h>

#include <numbers>

namespace cobot::sim {
namespace {

constexpr TimeMs kEpoch = 1'800'000'000'000;

Map corridor() {
  auto place = [](std::string id, Pose2 pose) {
    Place p;
    p.id = id;
    p.name = id;
    p.pose = pose;
    return p;
  };
  std::vector<Segment> walls{{{-10, -2}, {10, -2}}, {{10, -2}, {10, 2}}, {{10, 2}, {-10, 2}}, {{-10, 2}, {-10, -2}}};
  return Map("corridor", walls, {place("west", {-8, 0, 0}), place("east", {8, 0, std::numbers::pi})});
}

struct FakeFleet : FleetPort {
  std::vector<BookingRequest> booked;
  std::vector<std::pair<Utterance, TimeMs>> said;
  std::vector<std::string> stopped, started;
  Pose2 started_at;
  std::optional<BookingReply> answer;
  std::optional<BookingReply> book(const BookingRequest& request) override {
    booked.push_back(request);
    return answer;
  }
  void say(const Utterance& u, TimeMs t) override { said.emplace_back(u, t); }
  void stopProcess(const std::string& robot) override { stopped.push_back(robot); }
  void startProcess(const std::string& robot, const Pose2& at) override {
    started.push_back(robot);
    started_at = at;
  }
};

Scenario parse(const std::string& yaml) {
  auto result = parseScenario(yaml);
  if (auto* e = std::get_if<ScenarioError>(&result)) ADD_FAILURE() << e->message();
  return std::get<Scenario>(result);
}

BookingReply success(TaskId id) {
  BookingReply r;
  r.status = ReplyStatus::Success;
  r.task_id = id;
  r.robot = "r1";
  return r;
}

struct ScenarioRun {
  explicit ScenarioRun(const std::string& yaml) : world(map), executor(parse(yaml), map, kEpoch) {
    EXPECT_FALSE(world.addRobot({.id = "r1", .start = {-8, 0, 0}}));
    executor.populate(world);
  }
  void until(TimeMs t) {
    while (world.now() < t) {
      executor.runDue(world, fleet);
      executor.groundTruth(world.step(100).ground_truth);
    }
    executor.runDue(world, fleet);
  }
  Map map = corridor();
  World world;
  FakeFleet fleet;
  ScenarioExecutor executor;
};

TEST(ScenarioExecutor, BooksOnTheFleetClockAndJudgesTheTaskEvents) {
  ScenarioRun run(R"(
actions:
  - at: 2s
    book: {label: go, type: goto, destination: east, owner: Ana, window: {start: "+0s", end: "+1m"}}
  - at: 3s
    book: {label: now, type: goto, destination: west, owner: Ana, mode: now, robot: r1}
expect:
  - task_completes: {label: go, by: 30s}
  - task_completes: {label: now, by: 30s}
)");
  run.fleet.answer = success(7);
  run.until(2000);
  ASSERT_EQ(run.fleet.booked.size(), 1u);
  EXPECT_EQ(run.fleet.booked[0].mode, BookingMode::Window);
  EXPECT_EQ(run.fleet.booked[0].task.window_start, kEpoch + 2000);
  EXPECT_EQ(run.fleet.booked[0].task.window_end, kEpoch + 62'000);
  run.fleet.answer = success(8);
  run.until(3000);
  ASSERT_EQ(run.fleet.booked.size(), 2u);
  EXPECT_EQ(run.fleet.booked[1].mode, BookingMode::Now);
  EXPECT_EQ(run.fleet.booked[1].robot, "r1");

  run.executor.taskEvent({.robot = "r1", .task_id = 99, .kind = TaskEventKind::Completed, .stamp = kEpoch + 3000});
  run.executor.taskEvent({.robot = "r1", .task_id = 8, .kind = TaskEventKind::Started, .stamp = kEpoch + 3000});
  EXPECT_FALSE(run.executor.finished(3000));
  run.executor.taskEvent({.robot = "r1", .task_id = 8, .kind = TaskEventKind::Completed, .stamp = kEpoch + 12'000});
  run.executor.taskEvent({.robot = "r1", .task_id = 7, .kind = TaskEventKind::Failed, .stamp = kEpoch + 20'000});
  EXPECT_TRUE(run.executor.finished(20'000));
  const auto results = run.executor.results(20'000, true);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].verdict, Verdict::Failed);
  EXPECT_NE(results[0].reason.find("failed"), std::string::npos) << results[0].reason;
  EXPECT_EQ(results[1].verdict, Verdict::Passed);
  EXPECT_NE(results[1].reason.find("12s"), std::string::npos) << results[1].reason;
}

TEST(ScenarioExecutor, ARefusedOrUnansweredBookingFailsItsTask) {
  ScenarioRun run(R"(
actions:
  - at: 1s
    book: {label: a, type: goto, destination: east, owner: Ana}
  - at: 2s
    book: {label: b, type: goto, destination: east, owner: Ana}
expect:
  - task_completes: {label: a, by: 30s}
  - task_completes: {label: b, by: 30s}
)");
  BookingReply infeasible;
  infeasible.status = ReplyStatus::Infeasible;
  infeasible.reason = "robot r1 carries an object";
  run.fleet.answer = infeasible;
  run.until(1000);
  run.fleet.answer.reset();
  run.until(2000);
  const auto results = run.executor.results(2000, false);
  EXPECT_EQ(results[0].verdict, Verdict::Failed);
  EXPECT_EQ(results[1].verdict, Verdict::Failed);
  ASSERT_EQ(run.executor.problems().size(), 1u);  // only the missing reply is a broken run
  EXPECT_NE(run.executor.problems()[0].find("no reply"), std::string::npos);
}

TEST(ScenarioExecutor, PeopleSpeechAndRobotProcesses) {
  ScenarioRun run(R"(
people:
  - {id: ana, place: east}
actions:
  - at: 1s
    step_in_front: {person: ana, robot: r1}
  - at: 20s
    press_speak: {robot: r1, person: ana}
  - at: +1s
    say: {robot: r1, person: ana, text: "What are you doing?"}
  - at: +1s
    leave: ana
  - at: +1s
    stop_robot: r1
  - at: +1s
    restart_robot: r1
  - at: +1s
    step_in_front: {person: bob, robot: r1}
expect:
  - reply_contains: {robot: r1, phrase: "GOING TO", by: 40s}
)");
  run.until(20'000);
  ASSERT_EQ(run.world.people().size(), 1u);
  EXPECT_EQ(run.world.people()[0].activity, Activity::InFront);
  EXPECT_LT((run.world.people()[0].pose.position() - Vec2(-7.2, 0)).norm(), 0.1);
  ASSERT_EQ(run.fleet.said.size(), 1u);
  EXPECT_EQ(run.fleet.said[0].first, (Utterance{"r1", "ana", "", true}));
  EXPECT_EQ(run.fleet.said[0].second, kEpoch + 20'000);
  run.until(21'000);
  ASSERT_EQ(run.fleet.said.size(), 2u);
  EXPECT_EQ(run.fleet.said[1].first, (Utterance{"r1", "ana", "What are you doing?", false}));
  run.until(22'000);
  EXPECT_EQ(run.world.people()[0].activity, Activity::Leaving);
  run.until(23'000);
  EXPECT_EQ(run.fleet.stopped, std::vector<std::string>{"r1"});
  EXPECT_FALSE(run.world.robot("r1")->running);
  run.until(24'000);
  EXPECT_EQ(run.fleet.started, std::vector<std::string>{"r1"});
  EXPECT_EQ(run.fleet.started_at, run.world.robot("r1")->pose);
  EXPECT_TRUE(run.world.robot("r1")->running);
  run.until(25'000);
  ASSERT_EQ(run.executor.problems().size(), 1u);
  EXPECT_NE(run.executor.problems()[0].find("bob"), std::string::npos) << run.executor.problems()[0];

  EXPECT_FALSE(run.executor.finished(25'000));
  run.executor.reply("r1", "I am going to 7405.", kEpoch + 25'000);
  EXPECT_TRUE(run.executor.finished(25'000));
  EXPECT_EQ(run.executor.results(25'000, true)[0].verdict, Verdict::Passed);
}

TEST(ScenarioExecutor, GroundTruthDecidesReachesPlace) {
  ScenarioRun run(R"(
expect:
  - reaches_place: {robot: r1, place: west, by: 5s, within: 0.2}
  - reaches_place: {robot: r1, place: east, by: 5s}
)");
  run.until(6000);
  const auto results = run.executor.results(6000, true);
  EXPECT_EQ(results[0].verdict, Verdict::Passed);
  EXPECT_EQ(results[1].verdict, Verdict::Failed);
  EXPECT_TRUE(run.executor.finished(6000));
}

}  // namespace
}  // namespace cobot::sim
