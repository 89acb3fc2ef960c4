#include "robot/dds/robot_inputs.h"

#include "common/dds/qos.h"
#include "common/dds/topics.h"

#include <mutex>
#include <stdexcept>
#include <string_view>

namespace cobot::robot {

RobotInputs::RobotInputs(dds::Node& node) : node_(node) {}

// The readers go first: their callbacks use the map.
RobotInputs::~RobotInputs() {
  dialog_.reset();
  set_pose_.reset();
  scans_.reset();
  odometry_.reset();
  schedules_.reset();
}

void RobotInputs::add(const std::string& id, RobotInputHandler& handler) {
  std::unique_lock lock(mutex_);
  if (!robots_.emplace(id, &handler).second) throw std::invalid_argument("robot '" + id + "' is hosted twice");
}

void RobotInputs::remove(const std::string& id) {
  std::unique_lock lock(mutex_);
  if (auto it = robots_.find(id); it != robots_.end()) robots_.erase(it);
}

void RobotInputs::listen() {
  using namespace dds;
  if (schedules_) return;
  schedules_ = reader<msg::RobotSchedule>(topics::kRobotSchedule, qos::kSchedule, &RobotInputHandler::onSchedule);
  odometry_ = reader<msg::Odometry>(topics::kOdometry, qos::kStream, &RobotInputHandler::onOdometry);
  scans_ = reader<msg::LaserScan>(topics::kLaserScan, qos::kStream, &RobotInputHandler::onScan);
  set_pose_ = reader<msg::SetPoseRequest>(topics::kSetPoseRequest, qos::kRequest, &RobotInputHandler::onSetPose);
  dialog_ = reader<msg::DialogInput>(topics::kDialogInput, qos::kRequest, &RobotInputHandler::onDialogInput);
}

template <typename T>
std::unique_ptr<dds::Reader<T>> RobotInputs::reader(const char* topic, const char* qos,
                                                    void (RobotInputHandler::*deliver)(const T&)) {
  return node_.reader<T>(topic, qos, [this, deliver](const T& sample) {
    std::shared_lock lock(mutex_);
    if (auto it = robots_.find(std::string_view(sample.robot_id().c_str())); it != robots_.end())
      (it->second->*deliver)(sample);
  });
}

}  // namespace cobot::robot
