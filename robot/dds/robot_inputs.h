// The inputs of the robots one cobot-robot process hosts: each robot's schedule, odometry, laser
// scans, set-pose requests and dialog input, on that robot's own topics (common/dds/topics.h),
// so a reader hears only its robot's traffic, and on a secure bus only the server may write its
// schedule. A sample that names another robot than its topic's is refused and counted.
#pragma once

#include "common/dds/node.h"

#include <atomic>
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

  // Robot `id`'s samples go to `handler` until remove(id); its readers are made by listen(), or
  // at once after it. Throws std::invalid_argument for an id added already or one that cannot
  // name a topic.
  void add(const std::string& id, RobotInputHandler& handler);
  // No more samples for `id` once this returns (a callback in progress has finished).
  void remove(const std::string& id);
  // Creates the readers of every robot added so far; again: nothing.
  void listen();
  // Samples refused because they named another robot than their topic's.
  long misaddressed() const { return misaddressed_; }

 private:
  struct Readers {
    std::unique_ptr<dds::Reader<msg::RobotSchedule>> schedule;
    std::unique_ptr<dds::Reader<msg::Odometry>> odometry;
    std::unique_ptr<dds::Reader<msg::LaserScan>> scans;
    std::unique_ptr<dds::Reader<msg::SetPoseRequest>> set_pose;
    std::unique_ptr<dds::Reader<msg::DialogInput>> dialog;
  };
  Readers readersOf(const std::string& id);
  template <typename T>
  std::unique_ptr<dds::Reader<T>> reader(const std::string& id, const char* leaf, const char* qos,
                                         void (RobotInputHandler::*deliver)(const T&));

  dds::Node& node_;
  bool listening_ = false;
  std::atomic<long> misaddressed_{0};
  std::shared_mutex mutex_;  // shared by the readers' callbacks, exclusive to add and remove
  std::map<std::string, RobotInputHandler*, std::less<>> robots_;
  std::map<std::string, Readers> readers_;  // under mutex_ (exclusive)
};

}  // namespace cobot::robot
