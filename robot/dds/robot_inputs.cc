#include "robot/dds/robot_inputs.h"

#include "common/dds/qos.h"
#include "common/dds/topics.h"

#include <mutex>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace cobot::robot {

RobotInputs::RobotInputs(dds::Node& node) : node_(node) {}

// The readers go first: their callbacks use the map of handlers.
RobotInputs::~RobotInputs() {
  std::map<std::string, Readers> readers;
  {
    std::unique_lock lock(mutex_);
    readers.swap(readers_);
  }
}

void RobotInputs::add(const std::string& id, RobotInputHandler& handler) {
  if (!dds::topics::validTopicPart(id))
    throw std::invalid_argument("robot id '" + id + "' cannot name a topic (1-64 letters, digits, '_', '.', '-')");
  {
    std::unique_lock lock(mutex_);
    if (!robots_.emplace(id, &handler).second) throw std::invalid_argument("robot '" + id + "' is hosted twice");
    if (!listening_) return;
  }
  Readers readers = readersOf(id);
  std::unique_lock lock(mutex_);
  readers_[id] = std::move(readers);
}

void RobotInputs::remove(const std::string& id) {
  Readers readers;
  {
    std::unique_lock lock(mutex_);
    if (auto it = robots_.find(id); it != robots_.end()) robots_.erase(it);
    if (auto it = readers_.find(id); it != readers_.end()) {
      readers = std::move(it->second);
      readers_.erase(it);
    }
  }
  // `readers` go here, out of the lock: a callback still running waits for nothing of ours.
}

void RobotInputs::listen() {
  std::vector<std::string> ids;
  {
    std::unique_lock lock(mutex_);
    if (listening_) return;
    listening_ = true;
    for (const auto& [id, handler] : robots_) ids.push_back(id);
  }
  for (const auto& id : ids) {
    Readers readers = readersOf(id);
    std::unique_lock lock(mutex_);
    readers_[id] = std::move(readers);
  }
}

RobotInputs::Readers RobotInputs::readersOf(const std::string& id) {
  using namespace dds;
  Readers r;
  r.schedule = reader<msg::RobotSchedule>(id, topics::kSchedule, qos::kSchedule, &RobotInputHandler::onSchedule);
  r.odometry = reader<msg::Odometry>(id, topics::kOdometry, qos::kStream, &RobotInputHandler::onOdometry);
  r.scans = reader<msg::LaserScan>(id, topics::kLaserScan, qos::kStream, &RobotInputHandler::onScan);
  r.set_pose = reader<msg::SetPoseRequest>(id, topics::kSetPoseRequest, qos::kRequest, &RobotInputHandler::onSetPose);
  r.dialog = reader<msg::DialogInput>(id, topics::kDialogInput, qos::kRequest, &RobotInputHandler::onDialogInput);
  return r;
}

template <typename T>
std::unique_ptr<dds::Reader<T>> RobotInputs::reader(const std::string& id, const char* leaf, const char* qos,
                                                    void (RobotInputHandler::*deliver)(const T&)) {
  return node_.reader<T>(dds::topics::robot(id, leaf), qos, [this, id, deliver](const T& sample) {
    if (std::string_view(sample.robot_id().c_str()) != id) {
      ++misaddressed_;
      return;
    }
    std::shared_lock lock(mutex_);
    if (auto it = robots_.find(id); it != robots_.end()) (it->second->*deliver)(sample);
  });
}

}  // namespace cobot::robot
