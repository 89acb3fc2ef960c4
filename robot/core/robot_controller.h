// One robot's decisions, without middleware or threads of its own: what it does with the
// samples that came since its last control step (schedules, odometry, laser scans, operators'
// set-pose requests) and with what people said (dialog input). RobotNode (robot/dds) converts
// samples in and out; RobotRunner (robot/core/robot_runner.h) calls it on the fleet clock.
//
// Control step, step(now, inputs) -> outputs:
// - Schedules: the executive takes a newer revision (and refuses one far ahead of the clock).
// - Odometry, then scans, go to the pose source. A robot whose control loop fell behind does
//   not localize stale scans one by one: a scan older than RobotConfig::scan_late_after with a
//   newer one behind it is dropped (counted in ScanStats); the rest, at least the newest, are
//   localized in order after all the odometry that came with them.
// - Set-pose: the pose source starts again at the operator's pose and a navigation in progress
//   plans again from there (a fresh navigator). A repeated request (the client resends until it
//   hears a reply) gets the same reply and is not applied again; a request id reused with other
//   content, or a pose off the map, is refused.
// - Executive (tasks -> actions) and navigator (plan, path follower, obstacle stop) give the
//   velocity command: sent at every step when RobotConfig::command_period is 0 (the simulator's
//   lockstep paces its clock by them), else when it changes and every command_period.
// - Status: on every change of mode, task, action, load or schedule revision, else every
//   RobotConfig::status_period.
//
// Dialog step, dialogStep(now, heard) -> the robot's words. It may block in the ServerLink
// (a booking or a cancel), so a process calls it from another thread than step(); the two meet
// only in a small locked exchange (the robot's task for the dialog; in dialog, asks answered,
// a carried delivery handed over, for the control step). Dialog input with the "Speak" button,
// or any words while no ask is pending, goes to the dialog manager (the robot stops and is
// InDialog until the manager ends the dialog or times out); a press, or words that would start
// a dialog, only as often as RobotConfig::speak allows (SpeakGate). Outside a dialog, "yes",
// "thanks" or "I got it" while the robot asks answers that ask (or ends a telepresence session).
// The owner's "I got it" in a dialog hands the carried delivery over at the next control step.
// A conversation belongs to the speaker who started it: their words (and their Speak, which
// starts it over) go on with it; anybody else is told the robot is talking with someone else,
// and is heard once the conversation ended or timed out. Every line answering an utterance
// carries its speaker and number, the reply's last line says so, and an utterance with a number
// that gets no words (a press ignored as too soon) gets an empty last line.
#pragma once

#include "common/fleet.h"
#include "common/geometry.h"
#include "common/task.h"
#include "common/time.h"
#include "common/travel_oracle.h"
#include "robot/core/pose_source.h"
#include "robot/dialog/dialog_manager.h"
#include "robot/dialog/knowledge_base.h"
#include "robot/dialog/request_handler.h"
#include "robot/dialog/speak_gate.h"
#include "robot/executive/executive.h"
#include "robot/executive/navigator.h"
#include "robot/localization/scan.h"

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cobot::robot {

struct RobotConfig {
  std::string id;
  Pose2 start;
  PoseSourceKind pose_source = PoseSourceKind::Odometry;
  executive::ExecutiveOptions executive;
  executive::NavigatorOptions navigator;
  localization::LocalizerOptions localizer;  // PoseSourceKind::Localization
  dialog::DialogOptions dialog;
  // The dialog's intent model (robot/dialog/intent_model.h), shared by a process's robots; none:
  // the grammar alone.
  std::shared_ptr<const dialog::IntentModel> intent_model;
  dialog::SpeakPolicy speak;
  dialog::HandlerOptions handler;
  TimeMs status_period = 200;  // ms of fleet time between status samples (and on every change)
  // An unchanged velocity command is repeated this often; 0: at every control tick, which the
  // simulator's lockstep paces its clock by (sim/world/lockstep.h).
  TimeMs command_period = 0;
  std::chrono::milliseconds server_timeout{3000};  // wall time a booking or cancel may take
  TimeMs scan_late_after = 100;                    // a scan older than this (fleet ms) when localized counts as late
};

// What the robot measures of its own scan processing, for benchmarks (cobot-robot
// --stats-every): counts and CPU totals since the start, maxima since the previous take.
struct ScanStats {
  std::int64_t scans = 0;    // scans given to the pose source
  std::int64_t dropped = 0;  // scans not given to it: stale by the step, and a newer one had come
  std::int64_t late = 0;     // of them, older than RobotConfig::scan_late_after by then
  TimeMs age_max = 0;        // fleet ms from a scan's stamp to its processing, worst
  double cpu_ms = 0.0;       // thread CPU time spent in the pose source on scans
  double cpu_max_ms = 0.0;   // worst single scan
};

// The fleet server as the robot's dialog uses it. Calls block until the server answered or the
// link gave up (then a failure with its reason).
class ServerLink {
 public:
  virtual ~ServerLink() = default;
  virtual dialog::BookResult book(const Task& task, dialog::BookingMode mode, const std::string& robot) = 0;
  virtual dialog::CancelResult cancelCurrent(const std::string& robot, const std::string& requester,
                                             const std::string& pin) = 0;
};

struct StampedPose {
  Pose2 pose;
  TimeMs stamp = 0;
};

// The samples that came since the previous control step, oldest first.
struct ControlInputs {
  std::vector<RobotSchedule> schedules;
  std::vector<StampedPose> odometry;  // the wheel odometry, in its own frame
  std::vector<localization::ScanData> scans;
  std::vector<SetPoseRequest> set_pose;
};

// What the robot says: a line, the dialog state it was said in, and whether it ends the dialog;
// to whom, and in reply to which of their utterances.
struct Utterance {
  std::string text;
  std::string state;
  bool end_of_dialog = false;
  std::string to;                // the speaker addressed; empty: nobody (what its tasks make it say)
  std::int64_t in_reply_to = 0;  // Heard::utterance this answers; 0: none (a timeout's words)
  bool reply_complete = false;   // the last line of the reply to in_reply_to
  bool operator==(const Utterance&) const = default;
};

struct ControlOutputs {
  std::optional<navigation::Twist> command;  // a velocity command to send now
  std::optional<RobotStatus> status;         // a status to publish
  std::vector<TaskEvent> events;
  std::vector<Utterance> say;
  std::vector<SetPoseReply> set_pose_replies;
};

// One thing heard: the Speak button, a speaker, and what the recognizer made of the words.
struct Heard {
  bool speak_button = false;
  std::string speaker;
  std::vector<dialog::Hypothesis> nbest;  // best first; empty when nothing was said
  std::int64_t utterance = 0;             // the speaker's number for it; 0: none
};

class RobotController {
 public:
  // Everything passed by reference must outlive the controller; `planner` and `kb` may be shared
  // by the robots of one process (the control steps and the dialog steps each from one thread).
  RobotController(const TravelOracle& oracle, navigation::GlobalPlanner& planner, dialog::KnowledgeBase& kb,
                  ServerLink& server, RobotConfig config, TimeMs now);
  ~RobotController();
  RobotController(const RobotController&) = delete;
  RobotController& operator=(const RobotController&) = delete;

  const RobotConfig& config() const;
  ControlOutputs step(TimeMs now, ControlInputs inputs);
  std::vector<Utterance> dialogStep(TimeMs now, std::vector<Heard> heard);
  // The scan processing measured so far (control steps); resets the maxima.
  ScanStats takeScanStats();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::robot
