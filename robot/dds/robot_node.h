// One robot on DDS: the adapter of its RobotController (robot/core/robot_controller.h, where
// its decisions are). In: its schedule, odometry, laser scans, an operator's set-pose requests
// and dialog input (from the process's RobotInputs, which hands each robot its own), queued by
// the middleware's threads until the next step. Out: status, task events, velocity commands,
// the robot's words and set-pose replies. The controller's server link is the fleet server over
// FleetClient (the paper's TrySchedule / AbortTask).
//
// step() and dialogStep() are called by RobotRunner (robot/core/robot_runner.h) on the fleet
// clock, from a control thread and a dialog thread.
#pragma once

#include "common/time.h"
#include "common/travel_oracle.h"
#include "robot/core/robot_controller.h"
#include "robot/core/robot_runner.h"
#include "robot/dds/robot_inputs.h"

#include <memory>
#include <string>

namespace cobot::dds {
class Node;
}  // namespace cobot::dds

namespace cobot::robot {

class RobotNode final : public RunnableRobot {
 public:
  // Everything passed by reference must outlive the node; `inputs`, `planner` and `kb` may be
  // shared by the robots of one process. The node adds itself to `inputs` (call inputs.listen()
  // once every robot of the process is made) and removes itself when destroyed.
  RobotNode(dds::Node& node, RobotInputs& inputs, const TravelOracle& oracle, navigation::GlobalPlanner& planner,
            dialog::KnowledgeBase& kb, RobotConfig config, TimeMs now);
  ~RobotNode() override;

  const std::string& id() const override;
  void step(TimeMs now) override;
  void dialogStep(TimeMs now) override;
  void halt(TimeMs now) override;
  ScanStats takeScanStats() override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::robot
