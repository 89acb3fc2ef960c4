// Scenario files for cobot-sim: at given sim times, book tasks, move passers-by, make one step
// in front of a robot, say lines, press "Speak", stop or restart a robot; and expectations to
// check. This module parses a file (format: sim/scenarios/README.md) into plain structs, with
// line-numbered errors; ScenarioTimeline yields the actions that are due at a sim time, and
// Expectations judges the facts an executor observed. Times are sim milliseconds from the
// scenario's start; the executor adds the fleet clock's start epoch to task windows.
#pragma once

#include "common/geometry.h"
#include "common/map.h"
#include "common/task.h"
#include "common/time.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace cobot::sim {

enum class BookMode { Window, Now, AfterCurrent };
std::string_view toString(BookMode mode);  // "window", "now", "after_current"

struct BookTask {
  std::string label;  // the scenario's name for the task, used by expectations
  Task task;          // window_start / window_end in scenario time
  BookMode mode = BookMode::Window;
  std::string robot;  // required for Now and AfterCurrent
};
struct MovePerson {
  std::string person;
  std::string place;
};
struct StepInFront {
  std::string person;
  std::string robot;
};
struct Leave {
  std::string person;
  std::optional<std::string> place;  // none: back where they came from
};
struct Say {
  std::string robot;
  std::string speaker;  // the dialog's speaker id
  std::string text;
};
struct PressSpeak {
  std::string robot;
  std::string speaker;
};
struct StopRobot {
  std::string robot;
};
struct RestartRobot {
  std::string robot;
};

using Action = std::variant<BookTask, MovePerson, StepInFront, Leave, Say, PressSpeak, StopRobot, RestartRobot>;

struct TimedAction {
  TimeMs at = 0;
  int line = 0;
  Action action;
};

struct TaskCompletes {
  std::string label;
  TimeMs by = 0;
};
struct ReplyContains {
  std::string robot;
  std::string phrase;        // case-insensitive substring
  std::optional<TimeMs> by;  // none: by the end of the scenario
};
struct ReachesPlace {
  std::string robot;
  std::string place;
  TimeMs by = 0;
  double within = 0.5;  // metres from the place's pose
};

using Expectation = std::variant<TaskCompletes, ReplyContains, ReachesPlace>;

struct ExpectationItem {
  int line = 0;
  Expectation what;
};

// A passer-by present from the start, at a place or a pose.
struct ScenarioPerson {
  int line = 0;
  std::string id;
  std::optional<std::string> place;
  std::optional<Pose2> pose;
  double speed = 1.0;
  double radius = 0.25;
};

struct Scenario {
  std::string name;
  std::string description;
  std::optional<std::uint64_t> seed;
  std::optional<TimeMs> duration;
  std::vector<ScenarioPerson> people;
  std::vector<TimedAction> actions;  // in file order
  std::vector<ExpectationItem> expectations;

  // `duration` if given, else the latest action time or expectation deadline.
  TimeMs endTime() const;
};

struct ScenarioError {
  std::string source;
  int line = 0;  // 1-based, 0 when not tied to a line
  std::string reason;
  std::string message() const;  // "demo.yaml:12: unknown action 'jump'"
  bool operator==(const ScenarioError&) const = default;
};

using ScenarioResult = std::variant<Scenario, ScenarioError>;

ScenarioResult parseScenario(std::string_view yaml, std::string_view source = "<string>");
ScenarioResult loadScenario(const std::filesystem::path& path);

// Every place a scenario names (people, move, leave, book, reaches_place) checked against the
// map; one error per unknown place.
std::vector<ScenarioError> checkPlaces(const Scenario& scenario, const Map& map, std::string_view source = {});

// "90s", "12.5s", "1m30s": a scenario time as the files write it.
std::string formatSimTime(TimeMs t);

// The actions of a scenario in time order (file order among equal times), handed out once.
class ScenarioTimeline {
 public:
  explicit ScenarioTimeline(std::vector<TimedAction> actions);
  // The actions with at <= now not handed out before.
  std::vector<TimedAction> due(TimeMs now);
  std::optional<TimeMs> nextAt() const;
  bool done() const { return next_ >= actions_.size(); }

 private:
  std::vector<TimedAction> actions_;
  std::size_t next_ = 0;
};

enum class Verdict { Pending, Passed, Failed };
std::string_view toString(Verdict verdict);

struct ExpectationResult {
  int line = 0;
  std::string description;  // "task 'coffee' completes by 10m"
  Verdict verdict = Verdict::Pending;
  std::string reason;  // why it passed or failed
};

// Judges a scenario's expectations from observed facts. Facts must be fed in time order.
class Expectations {
 public:
  // Places are resolved on the map now; an unknown place fails its expectation.
  Expectations(std::vector<ExpectationItem> items, const Map& map);

  void taskEnded(std::string_view label, TaskStatus status, TimeMs t);
  void reply(std::string_view robot, std::string_view text, TimeMs t);
  void robotPose(std::string_view robot, const Pose2& pose, TimeMs t);

  // The verdicts at sim time `now`; with `final` (the scenario is over) nothing stays pending.
  std::vector<ExpectationResult> results(TimeMs now, bool final = false) const;

 private:
  struct Tracked {
    ExpectationItem item;
    std::optional<Vec2> place;  // ReachesPlace: resolved position
    std::optional<TimeMs> passed_at;
    std::string failure;   // a decisive failure seen (task failed, completed late)
    std::string evidence;  // latest reply text, closest approach, ...
    double closest = -1.0;
  };
  std::vector<Tracked> tracked_;
};

bool allPassed(const std::vector<ExpectationResult>& results);

}  // namespace cobot::sim
