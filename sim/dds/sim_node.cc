#include "sim/dds/sim_node.h"

#include "common/dds/convert.h"
#include "common/dds/fleet_client.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "common/log.h"

#include <condition_variable>
#include <map>
#include <mutex>

namespace cobot::sim {
struct SimNode::Impl {
  // One simulated robot's topics: what its drivers write, and what the simulator hears of it.
  struct Robot {
    std::unique_ptr<dds::Writer<msg::Odometry>> odometry;
    std::unique_ptr<dds::Writer<msg::LaserScan>> scans;
    std::unique_ptr<dds::Writer<msg::DialogInput>> dialog;
    std::unique_ptr<dds::Reader<msg::VelocityCommand>> commands;
    std::unique_ptr<dds::Reader<msg::TaskEvent>> events;
    std::unique_ptr<dds::Reader<msg::DialogOutput>> replies;
    std::unique_ptr<dds::Reader<msg::RobotStatus>> status;
  };

  Impl(const dds::DdsOptions& options, const std::vector<std::string>& ids)
      : node(options, "cobot-sim"),
        clock(node.writer<msg::SimClock>(dds::topics::kSimClock, dds::qos::kClock)),
        ground_truth(node.writer<msg::GroundTruthPose>(dds::topics::kGroundTruth, dds::qos::kStream)),
        people(node.writer<msg::PasserbyState>(dds::topics::kPasserby, dds::qos::kStream)),
        fleet(node, "cobot-sim") {
    for (const auto& id : ids) add(id);
  }

  void add(const std::string& id) {
    using namespace dds;
    if (!topics::validTopicPart(id))
      throw DdsError("robot id '" + id +
                     "' cannot name a topic: 1-64 letters, digits, '_', '.', '-', starting with a letter or digit");
    auto topic = [&](const char* leaf) { return topics::robot(id, leaf); };
    Robot& r = robots[id];
    r.odometry = node.writer<msg::Odometry>(topic(topics::kOdometry), qos::kStream);
    r.scans = node.writer<msg::LaserScan>(topic(topics::kLaserScan), qos::kStream);
    r.dialog = node.writer<msg::DialogInput>(topic(topics::kDialogInput), qos::kRequest);
    // What comes on a robot's topics is that robot's: a sample naming another is dropped.
    r.commands = node.reader<msg::VelocityCommand>(topic(topics::kVelocityCommand), qos::kStream,
                                                   [this, id](const msg::VelocityCommand& m) {
                                                     if (m.robot_id() != id) return;
                                                     {
                                                       std::lock_guard lock(mutex);
                                                       commands[id] = fromWire<VelocityCommand>(m);
                                                       TimeMs& tick = ticks[id];
                                                       tick = std::max(tick, static_cast<TimeMs>(m.stamp_ms()));
                                                     }
                                                     ticked.notify_all();
                                                   });
    r.events =
        node.reader<msg::TaskEvent>(topic(topics::kTaskEvent), qos::kRequest, [this, id](const msg::TaskEvent& m) {
          if (m.robot_id() != id) return;
          auto e = fromWire<TaskEvent>(m);
          std::lock_guard lock(mutex);
          events.push_back(std::move(e));
        });
    r.replies = node.reader<msg::DialogOutput>(topic(topics::kDialogOutput), qos::kRequest,
                                               [this, id](const msg::DialogOutput& m) {
                                                 if (m.robot_id() != id || m.text().empty())
                                                   return;  // an empty line only closes a reply
                                                 std::lock_guard lock(mutex);
                                                 replies.push_back({id, m.text(), m.stamp_ms()});
                                               });
    r.status =
        node.reader<msg::RobotStatus>(topic(topics::kStatus), qos::kStatus, [this, id](const msg::RobotStatus& m) {
          if (m.robot_id() != id) return;
          std::lock_guard lock(mutex);
          seen.insert(id);
        });
  }

  dds::Node node;
  std::unique_ptr<dds::Writer<msg::SimClock>> clock;
  std::unique_ptr<dds::Writer<msg::GroundTruthPose>> ground_truth;
  std::unique_ptr<dds::Writer<msg::PasserbyState>> people;
  dds::FleetClient fleet;
  std::string user, password;  // the scenario's sign-in, until it was tried

  mutable std::mutex mutex;
  std::condition_variable ticked;
  std::map<std::string, VelocityCommand> commands;
  std::map<std::string, TimeMs> ticks;  // fleet time of each robot's newest command
  std::vector<TaskEvent> events;
  std::vector<RobotReply> replies;
  std::int64_t utterances = 0;  // the passers-by's utterances sent: each one's number
  std::set<std::string> seen;

  // Last: the robots' readers' callbacks use the members above, so they go first on destruction.
  std::map<std::string, Robot> robots;
};

SimNode::SimNode(const dds::DdsOptions& options, const std::vector<std::string>& robots)
    : impl_(std::make_unique<Impl>(options, robots)) {}

SimNode::~SimNode() = default;

void SimNode::publishClock(TimeMs fleet_time, double rate, bool paused) {
  msg::SimClock c;
  c.sim_time_ms(fleet_time);
  c.rate(rate);
  c.paused(paused);
  impl_->clock->write(c);
}

namespace {

// One wire sample per call, refilled for each: constructing a generated type registers every
// TypeObject of its IDL files again (fastddsgen 2.3 with -typeobject, ~10 us CPU here), and a
// large fleet publishes thousands of samples a second.
template <typename Wire, typename Core>
void writeAll(dds::Writer<Wire>& writer, const std::vector<Core>& samples, TimeMs epoch) {
  if (samples.empty()) return;
  Wire wire;
  for (const auto& s : samples) {
    convert(s, wire);
    wire.stamp_ms(wire.stamp_ms() + epoch);
    writer.write(wire);
  }
}

// The same for samples that go on their robot's own topic: `writer_of(robot)` gives its writer
// (null for a robot this node does not publish for).
template <typename Wire, typename Core, typename WriterOf>
void writeEach(const std::vector<Core>& samples, TimeMs epoch, WriterOf writer_of) {
  if (samples.empty()) return;
  Wire wire;
  for (const auto& s : samples) {
    convert(s, wire);
    dds::Writer<Wire>* writer = writer_of(wire.robot_id());
    if (!writer) continue;
    wire.stamp_ms(wire.stamp_ms() + epoch);
    writer->write(wire);
  }
}

}  // namespace

void SimNode::publish(const StepOutput& out, TimeMs epoch) {
  auto& robots = impl_->robots;
  writeEach<msg::Odometry>(out.odometry, epoch, [&](const std::string& id) {
    auto it = robots.find(id);
    return it == robots.end() ? nullptr : it->second.odometry.get();
  });
  writeEach<msg::LaserScan>(out.scans, epoch, [&](const std::string& id) {
    auto it = robots.find(id);
    return it == robots.end() ? nullptr : it->second.scans.get();
  });
  writeAll(*impl_->ground_truth, out.ground_truth, epoch);
  writeAll(*impl_->people, out.people, epoch);
}

std::vector<VelocityCommand> SimNode::takeCommands() {
  std::lock_guard lock(impl_->mutex);
  std::vector<VelocityCommand> out;
  for (auto& [id, c] : impl_->commands) out.push_back(std::move(c));
  impl_->commands.clear();
  return out;
}

std::vector<TaskEvent> SimNode::takeTaskEvents() {
  std::lock_guard lock(impl_->mutex);
  return std::exchange(impl_->events, {});
}

std::vector<RobotReply> SimNode::takeReplies() {
  std::lock_guard lock(impl_->mutex);
  return std::exchange(impl_->replies, {});
}

std::set<std::string> SimNode::robotsSeen() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->seen;
}

std::map<std::string, TimeMs> SimNode::robotTicks() const {
  std::map<std::string, TimeMs> out;
  {
    std::lock_guard lock(impl_->mutex);
    out = impl_->ticks;
  }
  // A robot whose process is gone (its command writer unmatched) is not followed.
  std::erase_if(out, [&](const auto& entry) { return impl_->robots.at(entry.first).commands->matchedWriters() == 0; });
  return out;
}

void SimNode::waitForTick(std::chrono::microseconds at_most) const {
  std::unique_lock lock(impl_->mutex);
  impl_->ticked.wait_for(lock, at_most);
}

int SimNode::commandWriters() const {
  int writers = 0;
  for (const auto& [id, robot] : impl_->robots) writers += robot.commands->matchedWriters();
  return writers;
}

void SimNode::signInAs(std::string user, std::string password) {
  impl_->user = std::move(user);
  impl_->password = std::move(password);
}

bool SimNode::waitForServer(std::chrono::milliseconds timeout) {
  if (!impl_->fleet.waitForServer(timeout)) return false;
  if (impl_->user.empty() || !impl_->fleet.token().empty()) return true;
  const auto reply =
      impl_->fleet.login(impl_->user, impl_->password, std::max(timeout, std::chrono::milliseconds(2000)));
  if (!reply) return false;
  if (reply->status != ReplyStatus::Success)
    log::error("the scenario's sign-in as '{}' was refused: {}; its bookings will be too", impl_->user, reply->reason);
  else
    log::info("scenario signed in as {}{}", reply->user, reply->administrator ? " (administrator)" : "");
  impl_->user.clear();  // one try
  impl_->password.clear();
  return true;
}

std::optional<BookingReply> SimNode::book(const BookingRequest& request, std::chrono::milliseconds timeout) {
  return impl_->fleet.book(request, timeout);
}

void SimNode::say(const Utterance& utterance, TimeMs fleet_time) {
  msg::DialogInput in;
  in.robot_id(utterance.robot);
  in.speaker_id(utterance.speaker);
  in.stamp_ms(fleet_time);
  in.speak_button(utterance.speak_button);
  in.text(utterance.text);
  in.utterance_id(++impl_->utterances);
  if (!utterance.text.empty()) {
    msg::SpeechHypothesis best;
    best.text(utterance.text);
    best.confidence(1.0);
    in.alternatives().push_back(best);
  }
  auto robot = impl_->robots.find(utterance.robot);
  if (robot == impl_->robots.end()) {
    log::warn("scenario: no robot '{}' to speak to", utterance.robot);
    return;
  }
  robot->second.dialog->write(in);
}

}  // namespace cobot::sim
