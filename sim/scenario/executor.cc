#include "sim/scenario/executor.h"

#include "common/log.h"

#include <algorithm>

namespace cobot::sim {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};

BookingMode bookingMode(BookMode mode) {
  switch (mode) {
    case BookMode::Window: return BookingMode::Window;
    case BookMode::Now: return BookingMode::Now;
    case BookMode::AfterCurrent: return BookingMode::AfterCurrent;
  }
  return BookingMode::Window;
}

std::optional<TaskStatus> terminalStatus(TaskEventKind kind) {
  switch (kind) {
    case TaskEventKind::Completed: return TaskStatus::Completed;
    case TaskEventKind::Failed: return TaskStatus::Failed;
    case TaskEventKind::Cancelled: return TaskStatus::Cancelled;
    default: return std::nullopt;
  }
}

}  // namespace

ScenarioExecutor::ScenarioExecutor(Scenario scenario, const Map& map, TimeMs epoch)
    : scenario_(std::move(scenario)),
      epoch_(epoch),
      timeline_(scenario_.actions),
      expectations_(scenario_.expectations, map) {}

void ScenarioExecutor::populate(World& world) {
  for (const auto& p : scenario_.people) {
    Pose2 start;
    if (p.pose) {
      start = *p.pose;
    } else if (const Place* place = world.map().findPlace(*p.place)) {
      start = place->pose;
    } else {
      problems_.push_back("line " + std::to_string(p.line) + ": person '" + p.id + "': unknown place '" + *p.place +
                          "'");
      continue;
    }
    if (auto refusal = world.addPerson({.id = p.id, .start = start, .radius = p.radius, .speed = p.speed}))
      problems_.push_back("line " + std::to_string(p.line) + ": person '" + p.id + "' refused: " + refusal->reason);
  }
}

void ScenarioExecutor::runDue(World& world, FleetPort& fleet) {
  for (const auto& action : timeline_.due(world.now())) run(action, world, fleet);
}

void ScenarioExecutor::refused(const TimedAction& action, std::string_view what, const std::string& reason) {
  problems_.push_back("line " + std::to_string(action.line) + " (at " + formatSimTime(action.at) +
                      "): " + std::string(what) + " refused: " + reason);
  log::warn("scenario: {}", problems_.back());
}

void ScenarioExecutor::run(const TimedAction& action, World& world, FleetPort& fleet) {
  const TimeMs now = world.now();
  auto check = [&](std::string_view what, const Outcome& outcome) {
    if (outcome) refused(action, what, outcome->reason);
  };
  std::visit(
      Overloaded{
          [&](const BookTask& a) { book(action, a, fleet, now); },
          [&](const MovePerson& a) { check("move", world.walkTo(a.person, a.place)); },
          [&](const StepInFront& a) { check("step_in_front", world.stepInFront(a.person, a.robot)); },
          [&](const Leave& a) { check("leave", a.place ? world.leave(a.person, *a.place) : world.leave(a.person)); },
          [&](const Say& a) {
            fleet.say({a.robot, a.speaker, a.text, false}, epoch_ + now);
          },
          [&](const PressSpeak& a) {
            fleet.say({a.robot, a.speaker, {}, true}, epoch_ + now);
          },
          [&](const StopRobot& a) {
            check("stop_robot", world.stopRobot(a.robot));
            fleet.stopProcess(a.robot);
          },
          [&](const RestartRobot& a) {
            check("restart_robot", world.restartRobot(a.robot));
            if (const auto body = world.robot(a.robot)) fleet.startProcess(a.robot, body->pose);
          },
      },
      action.action);
}

void ScenarioExecutor::book(const TimedAction& action, const BookTask& a, FleetPort& fleet, TimeMs now) {
  BookingRequest request;
  request.mode = bookingMode(a.mode);
  request.robot = a.robot;
  request.task = a.task;
  request.task.window_start += epoch_;
  request.task.window_end += epoch_;
  const auto reply = fleet.book(request);
  if (!reply) {
    refused(action, "book '" + a.label + "'", "no reply from the server");
    expectations_.taskEnded(a.label, TaskStatus::Failed, now);
    return;
  }
  if (reply->status != ReplyStatus::Success) {
    // A refused booking is an outcome of the fleet, not a broken scenario: only the
    // expectations on the task judge it.
    log::info("scenario: booking '{}' {}: {}", a.label, toString(reply->status), reply->reason);
    expectations_.taskEnded(a.label, TaskStatus::Failed, now);
    return;
  }
  log::info("scenario: booked '{}' as task {} on {}", a.label, reply->task_id, reply->robot);
  labels_[reply->task_id] = a.label;
}

void ScenarioExecutor::taskEvent(const TaskEvent& event) {
  if (!terminalStatus(event.kind)) return;
  // Events of tasks the scenario did not book are not its business.
  const auto it = labels_.find(event.task_id);
  if (it != labels_.end()) expectations_.taskEnded(it->second, *terminalStatus(event.kind), event.stamp - epoch_);
}

void ScenarioExecutor::reply(const std::string& robot, const std::string& text, TimeMs fleet_time) {
  expectations_.reply(robot, text, fleet_time - epoch_);
}

void ScenarioExecutor::groundTruth(const std::vector<GroundTruth>& poses) {
  for (const auto& p : poses) expectations_.robotPose(p.robot_id, p.pose, p.stamp);
}

bool ScenarioExecutor::finished(TimeMs now) const {
  if (now >= scenario_.endTime()) return true;
  if (!timeline_.done() || scenario_.expectations.empty()) return false;
  const auto verdicts = expectations_.results(now, false);
  return std::none_of(verdicts.begin(), verdicts.end(),
                      [](const ExpectationResult& r) { return r.verdict == Verdict::Pending; });
}

std::vector<ExpectationResult> ScenarioExecutor::results(TimeMs now, bool final) const {
  return expectations_.results(now, final);
}

}  // namespace cobot::sim
