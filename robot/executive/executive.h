// The robot's executive: carries out the head task of its schedule as the paper's actions
// (actions.h), and follows the schedule as the server revises it.
//
// - A task starts when the robot, leaving now, would reach its first place no earlier than the
//   task's planned start (travel times from the TravelOracle); a resumed task starts at once.
// - A new revision whose head differs from the current task preempts it (TaskEvent Preempted)
//   unless the robot carries an object: then the current task goes on until what it carries
//   is delivered, and the switch happens then. A preempted task resumes later from its first
//   unfinished action, backed up to the navigation that leads to it (a navigation replans from
//   the current pose; a load already done is not repeated).
// - A current task missing from a new revision was ended or moved by the server (cancelled,
//   failed, reassigned): it is dropped at once with no event, since the server, which decided,
//   ignores events for finished tasks and a Cancelled from here would cancel a moved task.
// - An ask that nobody answers within `ask_timeout` either continues (the default: in
//   simulation nobody answers unless a scenario says so; a load is then taken as done) or
//   fails the task, as configured. A navigation the body reports as failed (unreachable goal)
//   fails the task with the reason. Never a hang.
// - While in dialog the body holds still, the task is kept and its ask timers are paused.
//
// Pure: the caller passes `now` and the pose, carries out the Directive (navigation, holding
// still) and reports back NavFeedback; events and utterances are collected for the caller to
// take. Task and place ids are the map's canonical ids.
#pragma once

#include "common/fleet.h"
#include "common/geometry.h"
#include "common/travel_oracle.h"
#include "robot/executive/actions.h"

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace cobot::executive {

enum class AskTimeout { Continue, Fail };

struct ExecutiveOptions {
  TimeMs ask_timeout = 20 * kSecondMs;  // the scheduler's service time of an ask
  AskTimeout on_ask_timeout = AskTimeout::Continue;
  TimeMs speak_duration = 5 * kSecondMs;  // how long a spoken message holds the robot
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

// What the body should do now.
struct Directive {
  enum class Kind { Idle, Navigate, Hold };
  Kind kind = Kind::Idle;
  std::uint64_t goal_id = 0;  // Navigate: a new id for every navigation (and every resumption)
  std::string place;          // Navigate: the place id
  Pose2 goal;                 // Navigate: the place's pose
  bool operator==(const Directive&) const = default;
};

// The body's report on the navigation with `goal_id`.
struct NavFeedback {
  enum class State { Working, Arrived, Failed };
  std::uint64_t goal_id = 0;
  State state = State::Working;
  std::string reason;  // Failed: why (no path, ...)
};

// What the executive is doing, for the robot's status and the dialog's GetTaskStatus().
struct ExecutionStatus {
  std::optional<Task> task;  // the current task
  int action_index = 0;
  std::string action;                // "navigate", "ask", ... ; empty when idle
  std::string destination;           // where the robot is heading (or is, while acting there)
  std::vector<std::string> carried;  // objects on board
  bool asking = false;               // an ask (or a telepresence session) waits for a person
  std::int64_t schedule_revision = 0;
};

class Executive {
 public:
  // `oracle` (and its map) must outlive the executive.
  Executive(std::string robot, const TravelOracle& oracle, ExecutiveOptions options = {});

  // A schedule revision; an older or repeated revision is ignored. The server's revisions start
  // at the fleet time it (re)started and rise by one per change, so a revision more than
  // kMaxRevisionLead ahead of `now` is refused: taken, it would lock the robot to that schedule
  // (every honest revision after it is "older"). True when the schedule was taken.
  static constexpr TimeMs kMaxRevisionLead = 24 * kHourMs;
  bool setSchedule(const RobotSchedule& schedule, TimeMs now);
  // One step at `now` with the robot at `pose`; `nav` reports on the last Navigate directive.
  Directive tick(TimeMs now, const Pose2& pose, const NavFeedback& nav = {});

  // A person answered the current ask ("done", "yes") or ended the telepresence session.
  // False when nothing was waiting for an answer.
  bool respond(TimeMs now);
  // The owner took the carried object on the spot: the current task is Completed. False when
  // nothing is carried.
  bool completeCarriedDelivery(TimeMs now);
  // In dialog the robot holds still and keeps its task; timers resume when the dialog ends.
  void setInDialog(bool in_dialog, TimeMs now);
  bool inDialog() const { return in_dialog_; }

  ExecutionStatus status() const;
  // Estimated end of the current task from `pose` (travel at the oracle's speed, asks and speech
  // at their full length); 0 when idle or when a place cannot be reached.
  TimeMs eta(TimeMs now, const Pose2& pose) const;

  std::vector<TaskEvent> takeEvents();
  std::vector<std::string> takeUtterances();               // what the robot says (asks, messages)
  const std::string& display() const { return display_; }  // the message on the screen

 private:
  struct Running {
    Task task;
    std::vector<Action> actions;
    std::size_t index = 0;
    bool entered = false;  // the current action has begun
    TimeMs entered_at = 0;
    bool answered = false;
    std::uint64_t goal_id = 0;
  };

  const Task* head() const;
  bool mayPreempt() const { return carried_.empty(); }
  void maybeStart(TimeMs now, const Pose2& pose);
  void preempt(TimeMs now, TaskId for_task);
  void enter(Running& r, TimeMs now);
  void finishAction(TimeMs now, const std::string& detail);
  void finishTask(TaskEventKind kind, TimeMs now, const std::string& detail);
  void emit(TaskEventKind kind, TimeMs now, const std::string& detail);
  const Place* place(const std::string& id) const;
  std::optional<TimeMs> travel(const Vec2& from, const std::string& to) const;

  std::string robot_;
  const TravelOracle& oracle_;
  ExecutiveOptions options_;
  std::optional<RobotSchedule> schedule_;
  std::optional<Running> current_;
  std::map<TaskId, std::size_t> resume_at_;  // preempted tasks: the action to resume from
  std::set<TaskId> finished_;                // ended here; the server's next revision drops them
  std::vector<std::string> carried_;
  bool in_dialog_ = false;
  TimeMs dialog_since_ = 0;
  TimeMs next_start_check_ = 0;  // a task not yet due is looked at again then
  std::uint64_t next_goal_ = 0;
  std::vector<TaskEvent> events_;
  std::vector<std::string> utterances_;
  std::string display_;
};

}  // namespace cobot::executive
