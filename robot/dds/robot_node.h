// One robot on DDS. In: its schedule, odometry, laser scans, dialog input and an operator's
// set-pose requests (from the process's RobotInputs, which hands each robot its own). Out: status (5 Hz and on
// every change), task events, velocity commands, the robot's words and set-pose replies. A
// set-pose restarts the pose source at the given pose and replans a navigation in progress
// from there. In between: the executive (tasks -> actions), the navigator (OMPL plan, path
// follower, obstacle stop), the pose source, and the dialog manager whose scheduling agent is
// the fleet server (the paper's TrySchedule / AbortTask over FleetClient).
//
// Dialog input with the "Speak" button, or any words while no ask is pending, goes to the dialog
// manager (the robot stops and is InDialog until the manager ends the dialog or times out); a
// press, or words that would start a dialog, only as often as RobotConfig::speak allows
// (SpeakGate), and dialogs are capped per session (DialogOptions::max_dialog, rest_after_cap);
// outside a dialog, "yes", "thanks" or "I got it" while the robot asks answers that ask (or
// ends a telepresence session).
//
// The process's control loop calls step() on the fleet clock; its dialog thread calls
// dialogStep(), which may block on the server. The two meet only through a small locked
// exchange: the dialog reads the robot's task status and tells it when it is in dialog, when a
// person answered an ask, and when a carried delivery was handed over on the spot.
//
// A robot whose control loop falls behind does not localize stale scans one by one: of the
// scans that arrived since its last step, one older than RobotConfig::scan_late_after with a
// newer one behind it is dropped (counted in ScanStats); the rest, at least the newest, are
// localized in order after all the odometry that came with them.
#pragma once

#include "common/geometry.h"
#include "common/time.h"
#include "common/travel_oracle.h"
#include "robot/dds/pose_source.h"
#include "robot/dds/robot_inputs.h"
#include "robot/dialog/dialog_manager.h"
#include "robot/dialog/knowledge_base.h"
#include "robot/dialog/request_handler.h"
#include "robot/dialog/speak_gate.h"
#include "robot/executive/executive.h"
#include "robot/executive/navigator.h"

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

namespace cobot::dds {
class Node;
class FleetClient;
}  // namespace cobot::dds

namespace cobot::robot {

struct RobotConfig {
  std::string id;
  Pose2 start;
  PoseSourceKind pose_source = PoseSourceKind::Odometry;
  exec::ExecutiveOptions executive;
  exec::NavigatorOptions navigator;
  dialog::DialogOptions dialog;
  dialog::SpeakPolicy speak;
  dialog::HandlerOptions handler;
  TimeMs status_period = 200;   // ms of fleet time between status samples (and on every change)
  TimeMs command_period = 200;  // an unchanged velocity command is repeated this often
  std::chrono::milliseconds server_timeout{3000};  // wall time a booking or cancel may take
  TimeMs scan_late_after = 100;  // a scan older than this (fleet ms) when localized counts as late
};

// What the robot measures of its own scan processing, for benchmarks (cobot-robot
// --stats-every): counts and CPU totals since the start, maxima since the previous take.
struct ScanStats {
  std::int64_t scans = 0;   // scans given to the pose source
  std::int64_t dropped = 0; // scans not given to it: stale by the step, and a newer one had come
  std::int64_t late = 0;    // of them, older than RobotConfig::scan_late_after by then
  TimeMs age_max = 0;       // fleet ms from a scan's stamp to its processing, worst
  double cpu_ms = 0.0;      // thread CPU time spent in the pose source on scans
  double cpu_max_ms = 0.0;  // worst single scan
};

class RobotNode {
 public:
  // Everything passed by reference must outlive the node; `inputs`, `planner` and `kb` may be
  // shared by the robots of one process (the control loop and the dialog thread each call them
  // from one thread only). The node adds itself to `inputs` (call inputs.listen() once every
  // robot of the process is made) and removes itself when destroyed.
  RobotNode(dds::Node& node, RobotInputs& inputs, const TravelOracle& oracle,
            nav::GlobalPlanner& planner, dialog::KnowledgeBase& kb, RobotConfig config, TimeMs now);
  ~RobotNode();

  const std::string& id() const;
  // One control step at fleet time `now`: inputs in, executive and navigator, outputs out.
  void step(TimeMs now);
  // The dialog at fleet time `now`: utterances heard, timeouts, the robot's replies.
  void dialogStep(TimeMs now);
  // Stops the base (on shutdown).
  void halt(TimeMs now);
  // The scan processing measured so far (control thread); resets the maxima.
  ScanStats takeScanStats();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::robot
