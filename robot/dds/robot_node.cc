#include "robot/dds/robot_node.h"

#include "common/dds/convert.h"
#include "common/dds/fleet_client.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "common/log.h"
#include "robot/dds/robot_convert.h"

#include <mutex>

namespace cobot::robot {

// The fleet server over the bus, as the robot's identity.
class FleetServerLink final : public ServerLink {
 public:
  FleetServerLink(dds::Node& node, const std::string& robot, std::chrono::milliseconds timeout)
      : client_(node, "cobot-robot-" + robot, robot), timeout_(timeout) {}

  dialog::BookResult book(const Task& task, dialog::BookingMode mode, const std::string& robot) override {
    BookingRequest request;
    request.mode = mode == dialog::BookingMode::Now ? BookingMode::Now : BookingMode::AfterCurrent;
    request.robot = robot;
    request.task = task;
    const auto reply = client_.book(request, timeout_);
    if (!reply) return {false, "no reply from the server", 0};
    if (reply->status != ReplyStatus::Success) return {false, reply->reason, 0};
    return {true, "", reply->task_id};
  }

  dialog::CancelResult cancelCurrent(const std::string& robot, const std::string& requester,
                                     const std::string& pin) override {
    const auto reply = client_.cancel({.robot = robot, .requester = requester, .pin = pin}, timeout_);
    if (!reply) return {dialog::CancelStatus::Failed, "no reply from the server"};
    switch (reply->status) {
      case ReplyStatus::Success: return {dialog::CancelStatus::Cancelled, ""};
      case ReplyStatus::Unauthorized:
        return {reply->field == "pin" ? dialog::CancelStatus::NeedPin : dialog::CancelStatus::Unauthorized,
                reply->reason};
      case ReplyStatus::NotFound: return {dialog::CancelStatus::NoTask, reply->reason};
      default: return {dialog::CancelStatus::Failed, reply->reason};
    }
  }

 private:
  dds::FleetClient client_;
  std::chrono::milliseconds timeout_;
};

struct RobotNode::Impl final : RobotInputHandler {
  Impl(dds::Node& node, RobotInputs& inputs, const TravelOracle& oracle, navigation::GlobalPlanner& planner,
       dialog::KnowledgeBase& kb, RobotConfig config, TimeMs now)
      : id(config.id),
        inputs(inputs),
        server(node, config.id, config.server_timeout),
        controller(oracle, planner, kb, server, std::move(config), now) {
    using namespace dds;
    status_writer = node.writer<msg::RobotStatus>(topics::robot(id, topics::kStatus), qos::kStatus);
    event_writer = node.writer<msg::TaskEvent>(topics::robot(id, topics::kTaskEvent), qos::kEvents);
    command_writer = node.writer<msg::VelocityCommand>(topics::robot(id, topics::kVelocityCommand), qos::kStream);
    say_writer = node.writer<msg::DialogOutput>(topics::robot(id, topics::kDialogOutput), qos::kRequest);
    set_pose_reply_writer = node.writer<msg::SetPoseReply>(topics::robot(id, topics::kSetPoseReply), qos::kReply);
    inputs.add(id, *this);
  }
  ~Impl() { inputs.remove(id); }

  // ---- middleware threads: this robot's samples into the inbox ----

  void onSchedule(const msg::RobotSchedule& w) override {
    auto schedule = dds::fromWire<RobotSchedule>(w);
    std::lock_guard lock(inbox_mutex);
    inbox.schedules.push_back(std::move(schedule));
  }
  void onOdometry(const msg::Odometry& w) override {
    std::lock_guard lock(inbox_mutex);
    inbox.odometry.push_back({dds::fromWire<Pose2>(w.pose()), w.stamp_ms()});
  }
  void onScan(const msg::LaserScan& w) override {
    auto data = toScanData(w);
    std::lock_guard lock(inbox_mutex);
    inbox.scans.push_back(std::move(data));
  }
  void onSetPose(const msg::SetPoseRequest& w) override {
    auto request = dds::fromWire<SetPoseRequest>(w);
    std::lock_guard lock(inbox_mutex);
    inbox.set_pose.push_back(std::move(request));
  }
  void onDialogInput(const msg::DialogInput& w) override {
    Heard h{w.speak_button(), w.speaker_id(), nbestOf(w), w.utterance_id()};
    std::lock_guard lock(inbox_mutex);
    if (heard.size() >= kMaxHeard) heard.erase(heard.begin());  // a flood keeps only its newest
    heard.push_back(std::move(h));
  }

  // ---- control and dialog threads: the controller, and its outputs onto the bus ----

  void step(TimeMs now) {
    ControlInputs in;
    {
      std::lock_guard lock(inbox_mutex);
      std::swap(in, inbox);
    }
    const ControlOutputs out = controller.step(now, std::move(in));
    for (const auto& reply : out.set_pose_replies) set_pose_reply_writer->write(dds::toWire<msg::SetPoseReply>(reply));
    if (out.command) sendCommand(*out.command, now);
    for (const auto& e : out.events)
      if (!event_writer->write(dds::toWire<msg::TaskEvent>(e))) log::error("{}: could not send a task event", id);
    say(out.say, now);
    if (out.status) status_writer->write(dds::toWire<msg::RobotStatus>(*out.status));
  }

  void dialogStep(TimeMs now) {
    std::vector<Heard> taken;
    {
      std::lock_guard lock(inbox_mutex);
      taken.swap(heard);
    }
    say(controller.dialogStep(now, std::move(taken)), now);
  }

  void sendCommand(const navigation::Twist& v, TimeMs now) {
    msg::VelocityCommand w;
    w.robot_id() = id;
    w.stamp_ms(now);
    w.vx(v.vx);
    w.vy(v.vy);
    w.omega(v.omega);
    command_writer->write(w);
  }

  void say(const std::vector<Utterance>& lines, TimeMs now) {
    for (const auto& line : lines) {
      msg::DialogOutput w;
      w.robot_id() = id;
      w.stamp_ms(now);
      w.text(line.text);
      w.dialog_state(line.state);
      w.end_of_dialog(line.end_of_dialog);
      w.speaker_id(line.to);
      w.in_reply_to(line.in_reply_to);
      w.reply_complete(line.reply_complete);
      say_writer->write(w);
    }
  }

  const std::string id;
  RobotInputs& inputs;
  FleetServerLink server;
  RobotController controller;
  static constexpr std::size_t kMaxHeard = 64;

  std::unique_ptr<dds::Writer<msg::RobotStatus>> status_writer;
  std::unique_ptr<dds::Writer<msg::TaskEvent>> event_writer;
  std::unique_ptr<dds::Writer<msg::VelocityCommand>> command_writer;
  std::unique_ptr<dds::Writer<msg::DialogOutput>> say_writer;
  std::unique_ptr<dds::Writer<msg::SetPoseReply>> set_pose_reply_writer;

  std::mutex inbox_mutex;  // middleware threads -> the steps
  ControlInputs inbox;
  std::vector<Heard> heard;
};

RobotNode::RobotNode(dds::Node& node, RobotInputs& inputs, const TravelOracle& oracle,
                     navigation::GlobalPlanner& planner, dialog::KnowledgeBase& kb, RobotConfig config, TimeMs now)
    : impl_(std::make_unique<Impl>(node, inputs, oracle, planner, kb, std::move(config), now)) {}

RobotNode::~RobotNode() = default;

const std::string& RobotNode::id() const { return impl_->id; }
void RobotNode::step(TimeMs now) { impl_->step(now); }
void RobotNode::dialogStep(TimeMs now) { impl_->dialogStep(now); }
void RobotNode::halt(TimeMs now) { impl_->sendCommand({}, now); }
ScanStats RobotNode::takeScanStats() { return impl_->controller.takeScanStats(); }

}  // namespace cobot::robot
