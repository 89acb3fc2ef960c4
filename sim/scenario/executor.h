// Carries out a scenario file (sim/scenario) in a running simulation: at each action's sim time
// it moves passers-by in the World, and through a FleetPort books tasks, says lines to robots,
// presses their "Speak" button, and stops or restarts their processes; it judges the
// scenario's expectations from the facts it is fed (task events, robots' replies, ground-truth
// poses). It has no middleware: cobot-sim's DDS node implements FleetPort, tests a fake.
// Times: `now` is the world's sim time (the scenario's time); facts from the fleet carry fleet
// time, which is the clock's start `epoch` plus sim time.
#pragma once

#include "common/booking.h"
#include "common/fleet.h"
#include "common/map.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cobot::sim {

// A line said to a robot (or its "Speak" button pressed, with no text), as its dialog input.
struct Utterance {
  std::string robot;
  std::string speaker;
  std::string text;
  bool speak_button = false;
  bool operator==(const Utterance&) const = default;
};

// The world outside the simulator that a scenario acts on.
class FleetPort {
 public:
  virtual ~FleetPort() = default;
  // The server's reply, or nullopt when it did not answer.
  virtual std::optional<BookingReply> book(const BookingRequest& request) = 0;
  virtual void say(const Utterance& utterance, TimeMs fleet_time) = 0;
  // Kills (starts) the robot's process when the simulator owns it; otherwise nothing. A
  // restarted process is told the pose its body is at, as an operator would set it.
  virtual void stopProcess(const std::string& robot) = 0;
  virtual void startProcess(const std::string& robot, const Pose2& at) = 0;
};

class ScenarioExecutor {
 public:
  // The scenario's places must have been checked against the map (checkPlaces).
  ScenarioExecutor(Scenario scenario, const Map& map, TimeMs epoch);

  const Scenario& scenario() const { return scenario_; }
  // Adds the scenario's people to the world; refusals become problems.
  void populate(World& world);
  // Carries out every action due at world.now() that was not carried out before.
  void runDue(World& world, FleetPort& fleet);

  // Facts, fed in time order.
  void taskEvent(const TaskEvent& event);
  void reply(const std::string& robot, const std::string& text, TimeMs fleet_time);
  void groundTruth(const std::vector<GroundTruth>& poses);

  // True when the run may end at `now`: past the scenario's end, or every action was carried
  // out and no expectation is still pending.
  bool finished(TimeMs now) const;
  std::vector<ExpectationResult> results(TimeMs now, bool final) const;
  // Actions that could not be carried out ("line 12: step_in_front refused: ...").
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  void run(const TimedAction& action, World& world, FleetPort& fleet);
  void book(const TimedAction& action, const BookTask& book, FleetPort& fleet, TimeMs now);
  void refused(const TimedAction& action, std::string_view what, const std::string& reason);

  Scenario scenario_;
  TimeMs epoch_;
  ScenarioTimeline timeline_;
  Expectations expectations_;
  std::map<TaskId, std::string> labels_;
  std::vector<std::string> problems_;
};

}  // namespace cobot::sim
