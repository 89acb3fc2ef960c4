// The inputs of the robots one cobot-robot process hosts, on one reader per topic: schedules,
// odometry, laser scans, set-pose requests and dialog input each go to the robot they name
// (robot_id); samples for robots not hosted here are dropped. One reader per topic and process,
// not per robot: every reader hears every robot's samples, so readers per robot cost a process
// of n robots n times the fleet's whole sensor traffic (benchmarks/RESULTS.md, "Fleet scale").
// Not content-filtered topics either: Fast DDS 2.9's writer-side filter evaluation crashes the
// writer (the simulator, the server) while filtered readers come and go (eProsima/Fast-DDS#4878).
#pragma once

#include "common/dds/node.h"

#include <functional>
#include <map>
#include <memory>
#include <shared_mutex>
#include <string>

namespace cobot::robot {

// What one robot takes in. Called on the middleware's threads, one topic at a time per robot
// or several at once: be quick (queue it) and lock what you share.
class RobotInputHandler {
 public:
  virtual void onSchedule(const msg::RobotSchedule& schedule) = 0;
  virtual void onOdometry(const msg::Odometry& odometry) = 0;
  virtual void onScan(const msg::LaserScan& scan) = 0;
  virtual void onSetPose(const msg::SetPoseRequest& request) = 0;
  virtual void onDialogInput(const msg::DialogInput& input) = 0;

 protected:
  ~RobotInputHandler() = default;
};

class RobotInputs {
 public:
  explicit RobotInputs(dds::Node& node);
  ~RobotInputs();
  RobotInputs(const RobotInputs&) = delete;
  RobotInputs& operator=(const RobotInputs&) = delete;

  // Robot `id`'s samples go to `handler` until remove(id). Add every robot before listen(): a
  // schedule is transient-local, its last sample per robot arrives when the reader matches, and
  // a robot not added by then misses it. Throws std::invalid_argument for an id added already.
  void add(const std::string& id, RobotInputHandler& handler);
  // No more samples for `id` once this returns (a callback in progress has finished).
  void remove(const std::string& id);
  // Creates the readers; again: nothing.
  void listen();

 private:
  template <typename T>
  std::unique_ptr<dds::Reader<T>> reader(const char* topic, const char* qos,
                                         void (RobotInputHandler::*deliver)(const T&));

  dds::Node& node_;
  std::shared_mutex mutex_;  // shared by the readers' callbacks, exclusive to add and remove
  std::map<std::string, RobotInputHandler*, std::less<>> robots_;
  std::unique_ptr<dds::Reader<msg::RobotSchedule>> schedules_;
  std::unique_ptr<dds::Reader<msg::Odometry>> odometry_;
  std::unique_ptr<dds::Reader<msg::LaserScan>> scans_;
  std::unique_ptr<dds::Reader<msg::SetPoseRequest>> set_pose_;
  std::unique_ptr<dds::Reader<msg::DialogInput>> dialog_;
};

}  // namespace cobot::robot
