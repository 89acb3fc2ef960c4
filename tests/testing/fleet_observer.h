// A DDS participant of a test's or a benchmark's own on a simulated fleet's bus: it follows the
// fleet clock, holds a FleetClient (to book and query), and hands every robot's status and task
// events, the simulator's ground truth and, when asked for, the passers-by and the robots' words
// to callbacks. What to keep of them is the caller's: the end-to-end harness keeps histories
// (tests/e2e/fleet_harness.h), the fleet benchmark measures (benchmarks/fleet/fleet_scale.cc).
// The callbacks run on the middleware's threads, more than one at a time: they must be quick and
// guard what they touch, and what they touch must be there before the observer and outlive it.
#pragma once

#include "common/dds/clock_follower.h"
#include "common/dds/convert.h"
#include "common/dds/dialog_link.h"
#include "common/dds/fleet_client.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "sim/dds/convert.h"

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cobot::testing {

// What the observer hands on: it reads a topic only for a callback that is set.
struct FleetObserverCallbacks {
  std::function<void(const RobotStatus&)> status;         // the watched robots' statuses
  std::function<void(const TaskEvent&)> task_event;       // their task events (progress reports too)
  std::function<void(const sim::GroundTruth&)> truth;     // the simulator's ground truth of every robot
  std::function<void(const sim::PersonState&)> passerby;  // the simulated passers-by
  // What the watched robots say; set, the observer also talks to them as a passer-by (dialog()).
  std::function<void(const dds::RobotWords&)> words;
};

class FleetObserver {
 public:
  // Participant `name` on bus `dds` (its client's ids and its speaker's name start with it),
  // watching `robots`.
  FleetObserver(const dds::DdsOptions& dds, const std::string& name, const std::vector<std::string>& robots,
                FleetObserverCallbacks callbacks)
      : callbacks_(std::move(callbacks)), node_(dds, name), client_(node_, name), follower_(node_, clock_) {
    for (const auto& id : robots) {
      if (callbacks_.status)
        readers_.push_back(node_.reader<msg::RobotStatus>(
            dds::topics::robot(id, dds::topics::kStatus), dds::qos::kStatus,
            [this](const msg::RobotStatus& m) { callbacks_.status(dds::fromWire<RobotStatus>(m)); }));
      if (callbacks_.task_event)
        readers_.push_back(node_.reader<msg::TaskEvent>(
            dds::topics::robot(id, dds::topics::kTaskEvent), dds::qos::kRequest,
            [this](const msg::TaskEvent& m) { callbacks_.task_event(dds::fromWire<TaskEvent>(m)); }));
    }
    if (callbacks_.truth)
      readers_.push_back(node_.reader<msg::GroundTruthPose>(
          dds::topics::kGroundTruth, dds::qos::kStream,
          [this](const msg::GroundTruthPose& m) { callbacks_.truth(dds::fromWire<sim::GroundTruth>(m)); }));
    if (callbacks_.passerby)
      readers_.push_back(node_.reader<msg::PasserbyState>(
          dds::topics::kPasserby, dds::qos::kStream,
          [this](const msg::PasserbyState& m) { callbacks_.passerby(dds::fromWire<sim::PersonState>(m)); }));
    if (callbacks_.words) dialog_.emplace(node_, name + "-passerby", robots, callbacks_.words);
  }

  dds::FleetClient& client() { return client_; }
  // The fleet clock as the simulator publishes it (still at 0 before its first sample).
  const SimClock& clock() const { return clock_; }
  bool waitForClock(std::chrono::milliseconds timeout) const { return follower_.waitForClock(timeout); }
  // The robots' dialog topics, as a passer-by speaks on them; only with a words callback.
  dds::DialogLink& dialog() {
    if (!dialog_) throw std::logic_error("FleetObserver::dialog(): the observer was given no words callback");
    return *dialog_;
  }

 private:
  const FleetObserverCallbacks callbacks_;
  dds::Node node_;
  dds::FleetClient client_;
  SimClock clock_;
  dds::ClockFollower follower_;
  std::optional<dds::DialogLink> dialog_;
  std::vector<std::unique_ptr<dds::ReaderBase>> readers_;  // destroyed first: no callback after
};

}  // namespace cobot::testing
