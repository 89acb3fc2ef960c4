// Drives the robots of one process on a clock (the fleet's: wall time, or the simulator's
// clock topic): a control loop that steps every robot every 50 ms of fleet time, woken by the
// clock, and a dialog thread that steps their dialogs every 100 ms (a dialog may wait on the
// server, so the robots keep moving meanwhile). On stop, the robots are halted. A tick that
// starts a whole period or more after it was due is late (a tick was missed); with
// `stats_every`, each robot's self-measurement (self_measurement.h) is logged that often.
#pragma once

#include "common/time.h"
#include "robot/core/robot_controller.h"

#include <atomic>
#include <string>
#include <vector>

namespace cobot::robot {

// A robot as the runner drives it (RobotNode: the controller on the bus).
class RunnableRobot {
 public:
  virtual ~RunnableRobot() = default;
  virtual const std::string& id() const = 0;
  virtual void step(TimeMs now) = 0;        // the control thread
  virtual void dialogStep(TimeMs now) = 0;  // the dialog thread
  virtual void halt(TimeMs now) = 0;        // stops the base
  virtual ScanStats takeScanStats() = 0;
};

struct RunnerOptions {
  TimeMs control_period = 50;  // fleet ms
  TimeMs dialog_period = 100;  // fleet ms
  TimeMs stats_every = 0;      // fleet ms between self-measurement lines; 0: none
};

class RobotRunner {
 public:
  RobotRunner(std::vector<RunnableRobot*> robots, const Clock& clock, RunnerOptions options = {});
  // Runs until `stop`; then halts every robot.
  void run(const std::atomic<bool>& stop);

 private:
  std::vector<RunnableRobot*> robots_;
  const Clock& clock_;
  RunnerOptions options_;
};

}  // namespace cobot::robot
