// cobot-sim's DDS endpoints: it publishes the fleet clock and, on each robot's own topics,
// what its drivers would (odometry, laser scans), plus passers-by and ground truth for
// evaluation; it takes each robot's velocity commands, task events, replies and status from
// that robot's topics; and it books tasks (signed in as the scenario's account) and speaks to
// robots for a scenario. Samples that arrive on the
// middleware's threads are queued and handed to the simulation thread by take*().
#pragma once

#include "common/booking.h"
#include "common/dds/options.h"
#include "common/fleet.h"
#include "sim/dds/convert.h"
#include "sim/scenario/executor.h"
#include "sim/world/world.h"

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace cobot::sim {

struct RobotReply {
  std::string robot;
  std::string text;
  TimeMs stamp = 0;  // fleet time
};

class SimNode {
 public:
  // Throws dds::DdsError when the participant or an endpoint cannot be created.
  SimNode(const dds::DdsOptions& options, const std::vector<std::string>& robots);
  ~SimNode();
  SimNode(const SimNode&) = delete;
  SimNode& operator=(const SimNode&) = delete;

  void publishClock(TimeMs fleet_time, double rate, bool paused);
  // Publishes a step's outputs with `epoch` added to the world's stamps.
  void publish(const StepOutput& out, TimeMs epoch);

  // The newest velocity command per robot received since the last call.
  std::vector<VelocityCommand> takeCommands();
  // Terminal and other task events, and robots' spoken replies, since the last call.
  std::vector<TaskEvent> takeTaskEvents();
  std::vector<RobotReply> takeReplies();
  // Robots that published a status since the node started.
  std::set<std::string> robotsSeen() const;
  // The fleet time of each robot's newest velocity command (its control loop's last tick), for
  // the robots whose process is up.
  std::map<std::string, TimeMs> robotTicks() const;
  // Returns when a velocity command arrives, or after `at_most`.
  void waitForTick(std::chrono::microseconds at_most) const;
  // Writers of velocity commands that matched (robot processes that are up, clock or not).
  int commandWriters() const;

  // Signs the scenario's bookings in as `user` (once the server answers): its bookings carry
  // that account's token. Without, they carry none and the server refuses them.
  void signInAs(std::string user, std::string password);
  // True once the server answers (and, with signInAs, the sign-in was answered).
  bool waitForServer(std::chrono::milliseconds timeout);
  std::optional<BookingReply> book(const BookingRequest& request, std::chrono::milliseconds timeout);
  void say(const Utterance& utterance, TimeMs fleet_time);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::sim
