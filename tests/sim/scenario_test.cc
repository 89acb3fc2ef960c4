// Scenario files: parsing (good files and each kind of bad input with its line), the
// timeline of actions, and the expectations evaluator.
#include "sim/scenario/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace cobot::sim {
namespace {

Scenario parsed(const std::string& yaml) {
  auto r = parseScenario(yaml, "t.yaml");
  if (auto* e = std::get_if<ScenarioError>(&r)) ADD_FAILURE() << e->message();
  return std::get_if<Scenario>(&r) ? std::get<Scenario>(r) : Scenario{};
}

ScenarioError error(const std::string& yaml) {
  auto r = parseScenario(yaml, "t.yaml");
  if (std::holds_alternative<Scenario>(r)) {
    ADD_FAILURE() << "parsed, but should not have:\n" << yaml;
    return {};
  }
  return std::get<ScenarioError>(r);
}

Map smallMap() {
  auto place = [](std::string id, std::string alias, Pose2 pose) {
    Place p;
    p.id = std::move(id);
    p.name = "Room " + p.id;
    p.aliases = {std::move(alias)};
    p.pose = pose;
    return p;
  };
  return Map("small", {{{0, 0}, {10, 0}}},
             {place("7405", "the meeting room", {2, 1, 0}), place("7447", "the kitchen", {8, 1, 0})});
}

const char* kGood = R"(name: demo
description: everything once
seed: 42
people:
  - id: ana
    place: "7405"
  - id: ben
    pose: [1, 2, 0.5]
    speed: 1.3
actions:
  - at: 10
    book:
      label: coffee
      type: deliver
      start: the kitchen
      destination: "7405"
      object: coffee
      owner: Ana Lima
      email: ana@example.org
      priority: 3
      window: {start: "+30s", end: 20m}
  - at: +5s
    book:
      label: round
      type: MultiObjectDeliver
      mode: after-current
      robot: cobot2
      stops:
        - {place: the kitchen, action: pickup, object: cups}
        - {place: "7405", action: dropoff}
  - at: 1m30s
    step_in_front: {person: ana, robot: cobot1}
  - at: +2.5
    press_speak: cobot1
  - at: +1s
    say: {robot: cobot1, person: ana, text: "What are you doing?"}
  - at: 2m
    move: {person: ben, place: the kitchen}
  - at: 2m
    leave: ana
  - at: +1s
    leave: {person: ben, place: "7405"}
  - at: 3m
    stop_robot: cobot2
  - at: +10s
    restart_robot: {robot: cobot2}
expect:
  - task_completes: {label: coffee, by: 10m}
  - reply_contains: {robot: cobot1, phrase: "going to"}
  - reaches_place: {robot: cobot1, place: the meeting room, by: 5m, within: 0.3}
)";

// ---- parsing -----------------------------------------------------------------------------

TEST(ScenarioParse, GoodFile) {
  const Scenario s = parsed(kGood);
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.seed, 42u);
  ASSERT_EQ(s.people.size(), 2u);
  EXPECT_EQ(s.people[0].place, "7405");
  EXPECT_EQ(s.people[1].pose, (Pose2{1, 2, 0.5}));
  EXPECT_DOUBLE_EQ(s.people[1].speed, 1.3);
  EXPECT_EQ(s.people[1].line, 7);

  ASSERT_EQ(s.actions.size(), 10u);
  const auto& coffee = std::get<BookTask>(s.actions[0].action);
  EXPECT_EQ(s.actions[0].at, 10'000);
  EXPECT_EQ(s.actions[0].line, 11);
  EXPECT_EQ(coffee.label, "coffee");
  EXPECT_EQ(coffee.task.type, TaskType::DeliverObject);
  EXPECT_EQ(coffee.task.start_location, "the kitchen");
  EXPECT_EQ(coffee.task.priority, 3);
  EXPECT_EQ(coffee.task.window_start, 40'000);        // +30s after the booking at 10 s
  EXPECT_EQ(coffee.task.window_end, 20 * kMinuteMs);  // absolute
  EXPECT_EQ(coffee.mode, BookMode::Window);

  const auto& round = std::get<BookTask>(s.actions[1].action);
  EXPECT_EQ(s.actions[1].at, 15'000);
  EXPECT_EQ(round.mode, BookMode::AfterCurrent);
  EXPECT_EQ(round.robot, "cobot2");
  ASSERT_EQ(round.task.stops.size(), 2u);
  EXPECT_EQ(round.task.stops[0], (TaskStop{"the kitchen", StopAction::Pickup, "cups"}));
  EXPECT_EQ(round.task.window_start, 15'000);  // default window: from the booking, one hour
  EXPECT_EQ(round.task.window_end, 15'000 + kHourMs);

  EXPECT_EQ(s.actions[2].at, 90'000);
  EXPECT_EQ(std::get<StepInFront>(s.actions[2].action).robot, "cobot1");
  EXPECT_EQ(s.actions[3].at, 92'500);
  EXPECT_EQ(std::get<PressSpeak>(s.actions[3].action).robot, "cobot1");
  EXPECT_EQ(std::get<Say>(s.actions[4].action).text, "What are you doing?");
  EXPECT_EQ(std::get<Say>(s.actions[4].action).speaker, "ana");
  EXPECT_EQ(std::get<MovePerson>(s.actions[5].action).place, "the kitchen");
  EXPECT_FALSE(std::get<Leave>(s.actions[6].action).place.has_value());
  EXPECT_EQ(std::get<Leave>(s.actions[7].action).place, "7405");
  EXPECT_EQ(s.actions[7].at, 121'000);
  EXPECT_EQ(std::get<StopRobot>(s.actions[8].action).robot, "cobot2");
  EXPECT_EQ(std::get<RestartRobot>(s.actions[9].action).robot, "cobot2");
  EXPECT_EQ(s.actions[9].at, 190'000);

  ASSERT_EQ(s.expectations.size(), 3u);
  EXPECT_EQ(std::get<TaskCompletes>(s.expectations[0].what).by, 10 * kMinuteMs);
  EXPECT_FALSE(std::get<ReplyContains>(s.expectations[1].what).by.has_value());
  EXPECT_DOUBLE_EQ(std::get<ReachesPlace>(s.expectations[2].what).within, 0.3);
  EXPECT_EQ(s.expectations[2].line, 50);
  EXPECT_EQ(s.endTime(), 10 * kMinuteMs);
}

TEST(ScenarioParse, EachKindOfBadInputNamesItsLine) {
  struct Case {
    std::string yaml;
    int line;
    std::string reason;
  };
  const std::vector<Case> cases{
      {"actions:\n  - at: 5\n    jump: {robot: cobot1}\n", 3, "unknown action 'jump'"},
      {"actions:\n  - at: 5\n    move: {person: ana, place: x, speed: 2}\n", 3, "unknown key 'speed' in move"},
      {"name: x\ncolour: red\n", 2, "unknown key 'colour' in scenario"},
      {"actions:\n  - at: soon\n    stop_robot: cobot1\n", 2, "bad time 'soon'"},
      {"actions:\n  - at: -5\n    stop_robot: cobot1\n", 2, "bad time '-5'"},
      {"actions:\n  - at: 5x\n    stop_robot: cobot1\n", 2, "bad time '5x'"},
      {"actions:\n  - stop_robot: cobot1\n", 2, "action needs 'at'"},
      {"actions:\n  - at: 1\n", 2, "item has 'at' but no action"},
      {"actions:\n  - at: 1\n    stop_robot: a\n    restart_robot: a\n", 4, "one action per item"},
      {"actions:\n  - at: 1\n    book: {label: a, type: teleport}\n", 3, "unknown task type 'teleport'"},
      {"actions:\n  - at: 1\n    book: {label: a, type: goto, mode: now}\n", 3, "mode 'now' needs a robot"},
      {"actions:\n  - at: 1\n    book: {label: a, type: goto, mode: asap, robot: r}\n", 3, "unknown mode 'asap'"},
      {"actions:\n  - at: 1\n    book:\n      type: goto\n", 4, "book needs 'label'"},
      {"actions:\n  - at: 1\n    book: {label: a, type: goto, window: {start: 5m, end: 1m}}\n", 3,
       "window ends before it starts"},
      {"actions:\n  - at: 1\n    book: {label: a, type: goto}\n  - at: 2\n    book: {label: a, type: goto}\n", 4,
       "task label 'a' is used twice"},
      {"actions:\n  - at: 1\n    book: {label: a, type: multi, stops: [{place: k, action: fetch}]}\n", 3,
       "unknown stop action 'fetch'"},
      {"expect:\n  - task_completes: {label: nope, by: 1m}\n", 2, "no task booked with label 'nope'"},
      {"expect:\n  - reply_contains: {robot: r, phrase: hi, by: +5s}\n", 2, "bad time '+5s'"},
      {"expect:\n  - robot_happy: {robot: r}\n", 2, "unknown expectation 'robot_happy'"},
      {"expect:\n  - reaches_place: {robot: r, place: k, by: 1m, within: 0}\n", 2, "'within' must be positive"},
      {"people:\n  - id: ana\n", 2, "needs a place or a pose"},
      {"people:\n  - id: ana\n    pose: [1, 2]\n", 3, "pose must be [x, y, theta]"},
      {"seed: -1\n", 1, "'seed' must be a non-negative integer"},
      {"actions: {at: 1}\n", 1, "'actions' must be a list"},
      {"name: x\nactions:\n  - at: 1\n    say: {robot: r, text: \"unterminated\n", 5, ""},  // YAML syntax
  };
  for (const auto& c : cases) {
    const ScenarioError e = error(c.yaml);
    EXPECT_EQ(e.line, c.line) << c.yaml << " -> " << e.message();
    EXPECT_NE(e.reason.find(c.reason), std::string::npos) << c.yaml << " -> " << e.message();
    EXPECT_EQ(e.source, "t.yaml");
  }
}

TEST(ScenarioParse, ErrorMessageCarriesFileAndLine) {
  EXPECT_EQ(error("name: x\ncolour: red\n").message(), "t.yaml:2: unknown key 'colour' in scenario");
  const auto missing = loadScenario("/nonexistent/x.yaml");
  ASSERT_TRUE(std::holds_alternative<ScenarioError>(missing));
  EXPECT_EQ(std::get<ScenarioError>(missing).line, 0);
}

TEST(ScenarioParse, PlacesAreCheckedAgainstTheMap) {
  const Scenario good = parsed(kGood);
  EXPECT_TRUE(checkPlaces(good, smallMap()).empty());
  const Scenario bad = parsed(
      "people:\n  - {id: a, place: attic}\nactions:\n  - at: 1\n    move: {person: a, place: cellar}\n"
      "  - at: 2\n    book: {label: t, type: goto, destination: roof}\n"
      "expect:\n  - reaches_place: {robot: r, place: garden, by: 1m}\n");
  const auto errors = checkPlaces(bad, smallMap(), "b.yaml");
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[0].message(), "b.yaml:2: unknown place 'attic' in people");
  EXPECT_EQ(errors[1].line, 4);
  EXPECT_EQ(errors[2].reason, "unknown place 'roof' in book");
  EXPECT_EQ(errors[3].line, 9);
}

TEST(ScenarioParse, ShippedExamplesParseAndUseTheDefaultMapsPlaces) {
  const std::filesystem::path dir = std::filesystem::path(COBOT_SOURCE_DIR) / "sim" / "scenarios";
  const auto map = loadMap(defaultMapPath());
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const auto r = loadScenario(entry.path());
    ASSERT_TRUE(std::holds_alternative<Scenario>(r)) << std::get<ScenarioError>(r).message();
    const Scenario& s = std::get<Scenario>(r);
    EXPECT_FALSE(s.actions.empty()) << entry.path();
    EXPECT_FALSE(s.expectations.empty()) << entry.path();
    if (const Map* m = std::get_if<Map>(&map))
      for (const auto& e : checkPlaces(s, *m, entry.path().string())) ADD_FAILURE() << e.message();
  }
  EXPECT_GE(files, 3);
  if (!std::holds_alternative<Map>(map))
    GTEST_SKIP() << "default map not loadable, places unchecked: " << std::get<MapError>(map).message();
}

TEST(ScenarioTime, Formats) {
  EXPECT_EQ(formatSimTime(0), "0s");
  EXPECT_EQ(formatSimTime(90'000), "1m30s");
  EXPECT_EQ(formatSimTime(12'500), "12.5s");
  EXPECT_EQ(formatSimTime(10 * kMinuteMs), "10m");
  EXPECT_EQ(formatSimTime(61'005), "1m1.005s");
}

// ---- timeline ----------------------------------------------------------------------------

TEST(ScenarioTimeline, YieldsDueActionsOnceInTimeOrder) {
  const Scenario s = parsed(
      "actions:\n  - at: 20\n    stop_robot: b\n  - at: 5\n    stop_robot: a\n"
      "  - at: 20\n    restart_robot: b\n  - at: +1s\n    restart_robot: c\n");
  ScenarioTimeline t(s.actions);
  EXPECT_EQ(t.nextAt(), 5'000);
  EXPECT_TRUE(t.due(4'999).empty());
  auto first = t.due(5'000);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(std::get<StopRobot>(first[0].action).robot, "a");
  EXPECT_TRUE(t.due(5'000).empty());  // handed out once
  auto later = t.due(60'000);
  ASSERT_EQ(later.size(), 3u);
  EXPECT_TRUE(std::holds_alternative<StopRobot>(later[0].action));  // file order among equal times
  EXPECT_TRUE(std::holds_alternative<RestartRobot>(later[1].action));
  EXPECT_EQ(later[2].at, 21'000);
  EXPECT_TRUE(t.done());
  EXPECT_FALSE(t.nextAt().has_value());
}

// ---- expectations ------------------------------------------------------------------------

std::vector<ExpectationItem> items(const std::string& yaml) { return parsed(yaml).expectations; }

const char* kBooked = "actions:\n  - at: 0\n    book: {label: coffee, type: goto, destination: \"7405\"}\n";

TEST(Expectations, TaskCompletesByItsDeadline) {
  const auto list = items(std::string(kBooked) + "expect:\n  - task_completes: {label: coffee, by: 1m}\n");
  Expectations on_time(list, smallMap());
  EXPECT_EQ(on_time.results(30'000)[0].verdict, Verdict::Pending);
  on_time.taskEnded("other", TaskStatus::Completed, 40'000);
  on_time.taskEnded("coffee", TaskStatus::Completed, 50'000);
  const auto r = on_time.results(50'000);
  EXPECT_EQ(r[0].verdict, Verdict::Passed);
  EXPECT_EQ(r[0].reason, "completed at 50s");
  EXPECT_EQ(r[0].description, "task 'coffee' completes by 1m");
  EXPECT_EQ(r[0].line, 5);
  EXPECT_TRUE(allPassed(r));

  Expectations late(list, smallMap());
  EXPECT_EQ(late.results(60'001)[0].verdict, Verdict::Failed);
  EXPECT_EQ(late.results(60'001)[0].reason, "not completed by 1m");
  late.taskEnded("coffee", TaskStatus::Completed, 70'000);
  EXPECT_EQ(late.results(70'000)[0].reason, "completed late, at 1m10s");

  Expectations failed(list, smallMap());
  failed.taskEnded("coffee", TaskStatus::Failed, 20'000);
  EXPECT_EQ(failed.results(20'000)[0].verdict, Verdict::Failed);
  EXPECT_EQ(failed.results(20'000)[0].reason, "task ended failed at 20s");
  EXPECT_FALSE(allPassed(failed.results(20'000)));
}

TEST(Expectations, ReplyContainsAPhrase) {
  const auto list = items(
      "expect:\n  - reply_contains: {robot: cobot1, phrase: Going To, by: 30s}\n"
      "  - reply_contains: {robot: cobot1, phrase: goodbye}\n");
  Expectations e(list, smallMap());
  e.reply("cobot2", "I am going to the kitchen", 1'000);  // another robot
  e.reply("cobot1", "Hello", 2'000);
  auto r = e.results(2'000);
  EXPECT_EQ(r[0].verdict, Verdict::Pending);
  e.reply("cobot1", "I am going to room 7405.", 10'000);
  r = e.results(10'000);
  EXPECT_EQ(r[0].verdict, Verdict::Passed);
  EXPECT_EQ(r[0].reason, "replied at 10s: 'I am going to room 7405.'");
  EXPECT_EQ(r[1].verdict, Verdict::Pending);  // no deadline: decided at the end
  r = e.results(100'000, /*final=*/true);
  EXPECT_EQ(r[1].verdict, Verdict::Failed);
  EXPECT_EQ(r[1].reason, "no such reply by the end; last: 'I am going to room 7405.'");

  Expectations too_late(list, smallMap());
  too_late.reply("cobot1", "going to the kitchen", 31'000);
  EXPECT_EQ(too_late.results(31'000)[0].verdict, Verdict::Failed);
  EXPECT_EQ(too_late.results(31'000)[0].reason, "no reply by 30s");
}

TEST(Expectations, RobotReachesAPlace) {
  const auto list = items(
      "expect:\n  - reaches_place: {robot: cobot1, place: the kitchen, by: 1m}\n"
      "  - reaches_place: {robot: cobot1, place: nowhere, by: 1m}\n");
  Expectations e(list, smallMap());
  e.robotPose("cobot1", {2, 1, 0}, 1'000);
  e.robotPose("cobot1", {7, 1, 0}, 20'000);
  auto r = e.results(20'000);
  EXPECT_EQ(r[0].verdict, Verdict::Pending);
  EXPECT_EQ(r[1].verdict, Verdict::Failed);
  EXPECT_EQ(r[1].reason, "unknown place 'nowhere'");
  EXPECT_EQ(e.results(60'001)[0].reason, "not there by 1m; closest 1.00 m");
  e.robotPose("cobot1", {8.3, 1.1, 0}, 30'000);
  r = e.results(30'000);
  EXPECT_EQ(r[0].verdict, Verdict::Passed);
  EXPECT_EQ(r[0].reason, "within 0.32 m at 30s");

  Expectations never(list, smallMap());
  EXPECT_EQ(never.results(0, true)[0].reason, "no pose of the robot seen by 1m");
}

}  // namespace
}  // namespace cobot::sim
