#include "sim/dds/sim_node.h"

#include "common/dds/convert.h"
#include "common/dds/fleet_client.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "common/log.h"

#include <map>
#include <mutex>

namespace cobot::sim {
struct SimNode::Impl {
  explicit Impl(const dds::DdsOptions& options)
      : node(options, "cobot-sim"),
        clock(node.writer<msg::SimClock>(dds::topics::kSimClock, dds::qos::kClock)),
        odometry(node.writer<msg::Odometry>(dds::topics::kOdometry, dds::qos::kStream)),
        scans(node.writer<msg::LaserScan>(dds::topics::kLaserScan, dds::qos::kStream)),
        ground_truth(node.writer<msg::GroundTruthPose>(dds::topics::kGroundTruth, dds::qos::kStream)),
        people(node.writer<msg::PasserbyState>(dds::topics::kPasserby, dds::qos::kStream)),
        dialog(node.writer<msg::DialogInput>(dds::topics::kDialogInput, dds::qos::kRequest)),
        fleet(node, "cobot-sim") {
    commands_reader = node.reader<msg::VelocityCommand>(
        dds::topics::kVelocityCommand, dds::qos::kStream, [this](const msg::VelocityCommand& m) {
          std::lock_guard lock(mutex);
          commands[m.robot_id().to_string()] = dds::fromWire<VelocityCommand>(m);
        });
    events_reader = node.reader<msg::TaskEvent>(dds::topics::kTaskEvent, dds::qos::kRequest,
                                                [this](const msg::TaskEvent& m) {
                                                  auto e = dds::fromWire<TaskEvent>(m);
                                                  std::lock_guard lock(mutex);
                                                  events.push_back(std::move(e));
                                                });
    replies_reader = node.reader<msg::DialogOutput>(dds::topics::kDialogOutput, dds::qos::kRequest,
                                                    [this](const msg::DialogOutput& m) {
                                                      std::lock_guard lock(mutex);
                                                      replies.push_back({m.robot_id().to_string(), m.text(), m.stamp_ms()});
                                                    });
    status_reader = node.reader<msg::RobotStatus>(dds::topics::kRobotStatus, dds::qos::kStatus,
                                                  [this](const msg::RobotStatus& m) {
                                                    std::lock_guard lock(mutex);
                                                    seen.insert(m.robot_id().to_string());
                                                  });
  }

  dds::Node node;
  std::unique_ptr<dds::Writer<msg::SimClock>> clock;
  std::unique_ptr<dds::Writer<msg::Odometry>> odometry;
  std::unique_ptr<dds::Writer<msg::LaserScan>> scans;
  std::unique_ptr<dds::Writer<msg::GroundTruthPose>> ground_truth;
  std::unique_ptr<dds::Writer<msg::PasserbyState>> people;
  std::unique_ptr<dds::Writer<msg::DialogInput>> dialog;
  dds::FleetClient fleet;
  std::string user, password;  // the scenario's sign-in, until it was tried

  mutable std::mutex mutex;
  std::map<std::string, VelocityCommand> commands;
  std::vector<TaskEvent> events;
  std::vector<RobotReply> replies;
  std::set<std::string> seen;

  // Readers last: their callbacks use the members above, so they go first on destruction.
  std::unique_ptr<dds::Reader<msg::VelocityCommand>> commands_reader;
  std::unique_ptr<dds::Reader<msg::TaskEvent>> events_reader;
  std::unique_ptr<dds::Reader<msg::DialogOutput>> replies_reader;
  std::unique_ptr<dds::Reader<msg::RobotStatus>> status_reader;
};

SimNode::SimNode(const dds::DdsOptions& options) : impl_(std::make_unique<Impl>(options)) {}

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

}  // namespace

void SimNode::publish(const StepOutput& out, TimeMs epoch) {
  writeAll(*impl_->odometry, out.odometry, epoch);
  writeAll(*impl_->scans, out.scans, epoch);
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

int SimNode::commandWriters() const { return impl_->commands_reader->matchedWriters(); }

void SimNode::signInAs(std::string user, std::string password) {
  impl_->user = std::move(user);
  impl_->password = std::move(password);
}

bool SimNode::waitForServer(std::chrono::milliseconds timeout) {
  if (!impl_->fleet.waitForServer(timeout)) return false;
  if (impl_->user.empty() || !impl_->fleet.token().empty()) return true;
  const auto reply = impl_->fleet.login(impl_->user, impl_->password, std::max(timeout, std::chrono::milliseconds(2000)));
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
  if (!utterance.text.empty()) {
    msg::SpeechHypothesis best;
    best.text(utterance.text);
    best.confidence(1.0);
    in.alternatives().push_back(best);
  }
  impl_->dialog->write(in);
}

}  // namespace cobot::sim
