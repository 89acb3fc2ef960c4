#include "robot/dds/robot_node.h"

#include "common/dds/convert.h"
#include "common/dds/fleet_client.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "common/log.h"
#include "common/throttle.h"
#include "robot/dds/robot_convert.h"
#include "robot/dialog/parser.h"

#include <algorithm>
#include <cctype>
#include <condition_variable>
#include <ctime>
#include <deque>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>

namespace cobot::robot {

namespace {

struct Heard {
  bool speak_button = false;
  std::string speaker;
  std::vector<dialog::Hypothesis> nbest;  // best first; empty when nothing was said
};

Heard heardFrom(const msg::DialogInput& in) { return {in.speak_button(), in.speaker_id(), nbestOf(in)}; }

nav::LaserScan toScan(const localization::ScanData& in) {
  return {in.angle_min, in.angle_increment, in.range_min, in.range_max, in.ranges};
}

double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string nearestPlace(const Map& map, const Vec2& p) {
  const Place* best = nullptr;
  for (const auto& place : map.places())
    if (!best || (place.pose.position() - p).squaredNorm() < (best->pose.position() - p).squaredNorm()) best = &place;
  return best ? best->id : "";
}

}  // namespace

struct RobotNode::Impl final : dialog::SchedulingAgent, RobotInputHandler {
  Impl(dds::Node& node, RobotInputs& inputs, const TravelOracle& oracle,
       nav::GlobalPlanner& planner, dialog::KnowledgeBase& kb, RobotConfig cfg, TimeMs now)
      : config(std::move(cfg)),
        inputs(inputs),
        map(oracle.map()),
        client(node, "cobot-robot-" + config.id, config.id),
        planner(planner),
        executive(config.id, oracle, config.executive),
        navigator(std::in_place, planner, config.navigator),
        pose(config.pose_source == PoseSourceKind::Localization ? makeLocalizerPose(map, config.start, now)
                                                                : makeOdometryPose(config.start)),
        handler(*this, map, config.handler),
        manager(kb, handler, [this] { return exchangeContext(); }, config.dialog) {
    using namespace dds;
    context.robot = config.id;
    context.here = nearestPlace(map, config.start.position());
    const std::string& id = config.id;
    status_writer = node.writer<msg::RobotStatus>(topics::robot(id, topics::kStatus), qos::kStatus);
    event_writer = node.writer<msg::TaskEvent>(topics::robot(id, topics::kTaskEvent), qos::kEvents);
    command_writer = node.writer<msg::VelocityCommand>(topics::robot(id, topics::kVelocityCommand), qos::kStream);
    say_writer = node.writer<msg::DialogOutput>(topics::robot(id, topics::kDialogOutput), qos::kRequest);
    set_pose_reply_writer = node.writer<msg::SetPoseReply>(topics::robot(id, topics::kSetPoseReply), qos::kReply);
    inputs.add(config.id, *this);
  }
  ~Impl() { inputs.remove(config.id); }

  // ---- middleware threads: this robot's samples into the inbox ----

  void onSchedule(const msg::RobotSchedule& w) override {
    auto schedule = dds::fromWire<RobotSchedule>(w);
    std::lock_guard lock(inbox_mutex);
    schedules.push_back(std::move(schedule));
  }
  void onOdometry(const msg::Odometry& w) override {
    std::lock_guard lock(inbox_mutex);
    odometry.push_back({dds::fromWire<Pose2>(w.pose()), w.stamp_ms()});
  }
  void onScan(const msg::LaserScan& w) override {
    auto data = toScanData(w);
    std::lock_guard lock(inbox_mutex);
    scans.push_back(std::move(data));
  }
  void onSetPose(const msg::SetPoseRequest& w) override {
    auto request = dds::fromWire<SetPoseRequest>(w);
    std::lock_guard lock(inbox_mutex);
    pose_requests.push_back(std::move(request));
  }
  void onDialogInput(const msg::DialogInput& w) override {
    auto h = heardFrom(w);
    std::lock_guard lock(inbox_mutex);
    if (heard.size() >= kMaxHeard) heard.pop_front();  // a flood keeps only its newest
    heard.push_back(std::move(h));
  }

  // ---- control thread ----

  void step(TimeMs now) {
    std::vector<RobotSchedule> new_schedules;
    std::vector<std::pair<Pose2, TimeMs>> odom;
    std::vector<localization::ScanData> new_scans;
    std::vector<SetPoseRequest> new_pose_requests;
    {
      std::lock_guard lock(inbox_mutex);
      new_schedules.swap(schedules);
      odom.swap(odometry);
      new_scans.swap(scans);
      new_pose_requests.swap(pose_requests);
    }
    for (const auto& s : new_schedules) {
      if (executive.setSchedule(s, now))
        log::info("{}: schedule revision {} ({} tasks)", config.id, s.revision, s.tasks.size());
      else if (s.revision > now + exec::Executive::kMaxRevisionLead)
        log::warn("{}: refused schedule revision {}: far ahead of the fleet clock (a forgery or a broken server)", config.id, s.revision);
    }
    // All the odometry first: the pose source keeps seconds of it and takes each scan's pose
    // from the odometry around its stamp.
    for (const auto& [p, stamp] : odom) pose->addOdometry(p, stamp);
    for (std::size_t i = 0; i < new_scans.size(); ++i) {
      const auto& scan = new_scans[i];
      const TimeMs age = now - scan.stamp;
      if (age > config.scan_late_after && i + 1 < new_scans.size()) {  // stale, and a newer one is here
        ++scan_stats.dropped;
        continue;
      }
      const double cpu_before = threadCpuMs();
      pose->addScan(scan, now);
      const double cpu = threadCpuMs() - cpu_before;
      ++scan_stats.scans;
      if (age > config.scan_late_after) ++scan_stats.late;
      scan_stats.age_max = std::max(scan_stats.age_max, age);
      scan_stats.cpu_ms += cpu;
      scan_stats.cpu_max_ms = std::max(scan_stats.cpu_max_ms, cpu);
      last_scan = toScan(scan);
      last_scan_stamp = scan.stamp;
      have_scan = true;
    }
    for (const auto& r : new_pose_requests) answerSetPose(r, now);

    int responses = 0;
    bool complete = false;
    bool dialog_active = false;
    {
      std::lock_guard lock(exchange_mutex);
      dialog_active = in_dialog;
      std::swap(responses, respond_requests);
      complete = complete_requested && !complete_result;
    }
    executive.setInDialog(dialog_active, now);
    for (int i = 0; i < responses; ++i) executive.respond(now);
    if (complete) {
      const bool done = executive.completeCarriedDelivery(now);
      {
        std::lock_guard lock(exchange_mutex);
        complete_result = done;
      }
      exchange_changed.notify_all();
    }

    const Pose2 here = pose->pose();
    const exec::Directive directive = executive.tick(now, here, feedback);
    const exec::NavigatorStep nav = navigator->update(directive, here, now, have_scan ? &last_scan : nullptr,
                                                     last_scan_stamp);
    if (nav.feedback.state == exec::NavFeedback::State::Failed && feedback.state != nav.feedback.state)
      log::warn("{}: navigation to {} failed: {}", config.id, directive.place, nav.feedback.reason);
    feedback = nav.feedback;
    blocked = nav.blocked;
    sendCommand(nav.command, now);

    for (const auto& e : executive.takeEvents()) {
      if (e.kind != TaskEventKind::ActionProgress)
        log::info("{}: task {} {} {}", config.id, e.task_id, toString(e.kind), e.detail);
      if (!event_writer->write(dds::toWire<msg::TaskEvent>(e))) log::error("{}: could not send a task event", config.id);
    }
    for (const auto& text : executive.takeUtterances()) say(text, "executing", false, now);

    const exec::ExecutionStatus s = executive.status();
    publishStatus(s, here, now);
    std::lock_guard lock(exchange_mutex);
    context.current = s.task;
    context.carrying = !s.carried.empty();
    context.here = nearestPlace(map, here.position());
    asking = s.asking;
  }

  // An operator's pose: the pose source starts again there, and a navigation in progress plans
  // again from it (a fresh navigator: the old plan started where the robot wrongly thought it
  // was). The reply carries the estimate right after; a repeated request (the client resends
  // until it hears a reply) gets the same reply and is not applied again.
  void answerSetPose(const SetPoseRequest& r, TimeMs now) {
    const auto same = [&](const auto& a) { return a.first.client_id == r.client_id && a.first.request_id == r.request_id; };
    SetPoseReply reply{r.client_id, r.request_id, config.id};
    if (auto it = std::find_if(pose_replies.begin(), pose_replies.end(), same); it != pose_replies.end()) {
      if (it->first == r) {
        set_pose_reply_writer->write(dds::toWire<msg::SetPoseReply>(it->second));
        return;
      }
      reply.status = ReplyStatus::Invalid;
      reply.reason = "request id reused with different content";
      set_pose_reply_writer->write(dds::toWire<msg::SetPoseReply>(reply));
      return;
    }
    if (auto why = checkGivenPose(map, r.pose, r.sigma_xy, r.sigma_theta)) {
      reply.status = ReplyStatus::Invalid;
      reply.reason = *why;
      log::warn("{}: refused a set-pose from {}: {}", config.id, r.client_id, *why);
    } else {
      const Pose2 before = pose->pose();
      pose->setPose(r.pose, now, r.sigma_xy, r.sigma_theta);
      navigator.emplace(planner, config.navigator);
      reply.pose = pose->pose();
      log::info("{}: pose set to ({:.2f}, {:.2f}, {:.1f} deg) by {}; was ({:.2f}, {:.2f}, {:.1f} deg)", config.id,
                r.pose.x, r.pose.y, r.pose.theta * 180.0 / std::numbers::pi, r.client_id, before.x, before.y,
                before.theta * 180.0 / std::numbers::pi);
    }
    pose_replies.emplace_back(r, reply);
    if (pose_replies.size() > 32) pose_replies.pop_front();
    set_pose_reply_writer->write(dds::toWire<msg::SetPoseReply>(reply));
  }

  void sendCommand(const nav::Twist& v, TimeMs now, bool force = false) {
    if (!force && v == last_command && now - last_command_sent < config.command_period) return;
    msg::VelocityCommand w;
    w.robot_id() = config.id;
    w.stamp_ms(now);
    w.vx(v.vx);
    w.vy(v.vy);
    w.omega(v.omega);
    command_writer->write(w);
    last_command = v;
    last_command_sent = now;
  }

  RobotMode mode(const exec::ExecutionStatus& s) const {
    if (executive.inDialog()) return RobotMode::InDialog;
    if (pose->lost()) return RobotMode::Lost;
    if (blocked) return RobotMode::Blocked;
    return s.task ? RobotMode::Executing : RobotMode::Idle;
  }

  void publishStatus(const exec::ExecutionStatus& s, const Pose2& here, TimeMs now) {
    RobotStatus status;
    status.robot = config.id;
    status.stamp = now;
    status.pose = here;
    status.pose_confidence = pose->confidence();
    status.mode = mode(s);
    status.current_task = s.task ? s.task->id : 0;
    if (s.task) status.current_task_type = s.task->type;
    status.current_action = s.action;
    status.destination = s.destination;
    status.objects_carried = s.carried;
    status.schedule_revision = s.schedule_revision;
    const bool changed = status.mode != last_status.mode || status.current_task != last_status.current_task ||
                         status.current_action != last_status.current_action ||
                         status.objects_carried != last_status.objects_carried ||
                         status.schedule_revision != last_status.schedule_revision;
    if (!changed && now - last_status.stamp < config.status_period) return;
    status.eta = executive.eta(now, here);
    status_writer->write(dds::toWire<msg::RobotStatus>(status));
    last_status = status;
  }

  void say(const std::string& text, const std::string& state, bool end, TimeMs now) {
    if (!text.empty()) log::info("{} says: {}", config.id, text);
    msg::DialogOutput w;
    w.robot_id() = config.id;
    w.stamp_ms(now);
    w.text(text);
    w.dialog_state(state);
    w.end_of_dialog(end);
    say_writer->write(w);
  }

  // ---- dialog thread ----

  void dialogStep(TimeMs now) {
    std::deque<Heard> inputs;
    {
      std::lock_guard lock(inbox_mutex);
      inputs.swap(heard);
    }
    for (const Heard& h : inputs) {
      if (!h.nbest.empty()) log::info("{} hears {}: {}", config.id, h.speaker, h.nbest.front().text);
      if (!h.speak_button && !h.nbest.empty() && !manager.active() && answersAsk(h)) {
        {
          std::lock_guard lock(exchange_mutex);
          ++respond_requests;
        }
        say("Thank you.", "executing", false, now);
        continue;
      }
      // A press, or words that would start a dialog, only as often as the speak policy allows.
      if ((h.speak_button || (!manager.active() && !h.nbest.empty())) && !speak_gate.admit(h.speaker, now)) {
        if (std::uint64_t held = 0; ignored_presses.admit("speak", held))
          log::info("{}: Speak from '{}' ignored: too soon after the last one{}", config.id, h.speaker, log::heldBack(held));
        continue;
      }
      if (h.speak_button) publish(manager.start(now), now);
      if (h.nbest.size() == 1) publish(manager.hear(h.nbest.front().text, now), now);
      if (h.nbest.size() > 1) publish(manager.hear(h.nbest, now), now);
    }
    publish(manager.tick(now), now);
    const bool active = manager.active();
    std::lock_guard lock(exchange_mutex);
    if (active != in_dialog) log::info("{}: {} dialog", config.id, active ? "in" : "out of");
    in_dialog = active;
  }

  // Outside a dialog, "yes", "done, thanks" or "I got it" answers the ask the robot is making.
  bool answersAsk(const Heard& h) {
    {
      std::lock_guard lock(exchange_mutex);
      if (!asking) return false;
    }
    const auto intent = dialog::parseBest(h.nbest).intent;
    return intent == dialog::Intent::Yes || intent == dialog::Intent::Thanks || intent == dialog::Intent::ThanksGotIt;
  }

  void publish(const dialog::DialogStep& step, TimeMs now) {
    const std::string state(dialog::toString(step.state));
    for (std::size_t i = 0; i < step.say.size(); ++i) say(step.say[i], state, step.ended && i + 1 == step.say.size(), now);
    if (step.ended && step.say.empty()) say("", state, true, now);
  }

  dialog::RobotContext exchangeContext() {
    std::lock_guard lock(exchange_mutex);
    return context;
  }

  // ---- the scheduling agent (dialog thread) ----

  dialog::BookResult book(const Task& task, dialog::BookingMode mode, const std::string& robot) override {
    BookingRequest request;
    request.mode = mode == dialog::BookingMode::Now ? BookingMode::Now : BookingMode::AfterCurrent;
    request.robot = robot;
    request.task = task;
    const auto reply = client.book(request, config.server_timeout);
    if (!reply) return {false, "no reply from the server", 0};
    if (reply->status != ReplyStatus::Success) return {false, reply->reason, 0};
    log::info("{}: booked task {} ({}) for {}", config.id, reply->task_id, toString(request.mode), task.owner_name);
    return {true, "", reply->task_id};
  }

  dialog::CancelResult cancelCurrent(const std::string& robot, const std::string& requester) override {
    CancelRequest request;
    request.robot = robot;
    request.requester = requester;
    const auto reply = client.cancel(request, config.server_timeout);
    if (!reply) return {dialog::CancelStatus::Failed, "no reply from the server"};
    switch (reply->status) {
      case ReplyStatus::Success: return {dialog::CancelStatus::Cancelled, ""};
      case ReplyStatus::Unauthorized: return {dialog::CancelStatus::Unauthorized, reply->reason};
      case ReplyStatus::NotFound: return {dialog::CancelStatus::NoTask, reply->reason};
      default: return {dialog::CancelStatus::Failed, reply->reason};
    }
  }

  dialog::CompleteResult completeCarriedDelivery(const std::string&, const std::string& requester) override {
    std::unique_lock lock(exchange_mutex);
    if (!context.current || !context.carrying) return {dialog::CompleteStatus::NothingCarried, ""};
    if (lower(requester) != lower(context.current->owner_name))
      return {dialog::CompleteStatus::NotOwner, "the delivery is for " + context.current->owner_name};
    complete_requested = true;
    complete_result.reset();
    const bool answered = exchange_changed.wait_for(lock, config.server_timeout, [&] { return complete_result.has_value(); });
    const bool done = answered && *complete_result;
    complete_requested = false;
    complete_result.reset();
    if (!done) return {dialog::CompleteStatus::Failed, answered ? "nothing carried any more" : "the robot did not answer"};
    return {dialog::CompleteStatus::Completed, ""};
  }

  RobotConfig config;
  RobotInputs& inputs;
  const Map& map;
  dds::FleetClient client;
  nav::GlobalPlanner& planner;
  exec::Executive executive;
  std::optional<exec::Navigator> navigator;  // always set; a pose reset makes a fresh one
  std::unique_ptr<PoseSource> pose;
  dialog::RequestHandler handler;
  dialog::DialogManager manager;
  dialog::SpeakGate speak_gate{config.speak};  // dialog thread
  log::Throttle ignored_presses;
  static constexpr std::size_t kMaxHeard = 64;

  std::unique_ptr<dds::Writer<msg::RobotStatus>> status_writer;
  std::unique_ptr<dds::Writer<msg::TaskEvent>> event_writer;
  std::unique_ptr<dds::Writer<msg::VelocityCommand>> command_writer;
  std::unique_ptr<dds::Writer<msg::DialogOutput>> say_writer;
  std::unique_ptr<dds::Writer<msg::SetPoseReply>> set_pose_reply_writer;

  // Middleware threads -> control and dialog.
  std::mutex inbox_mutex;
  std::vector<RobotSchedule> schedules;
  std::vector<std::pair<Pose2, TimeMs>> odometry;
  std::vector<localization::ScanData> scans;
  std::deque<Heard> heard;
  std::vector<SetPoseRequest> pose_requests;

  // Control <-> dialog.
  std::mutex exchange_mutex;
  std::condition_variable exchange_changed;
  dialog::RobotContext context;
  bool asking = false;
  bool in_dialog = false;
  int respond_requests = 0;
  bool complete_requested = false;
  std::optional<bool> complete_result;

  // Control state.
  ScanStats scan_stats;
  nav::LaserScan last_scan;
  TimeMs last_scan_stamp = 0;
  bool have_scan = false;
  exec::NavFeedback feedback;
  bool blocked = false;
  std::deque<std::pair<SetPoseRequest, SetPoseReply>> pose_replies;  // the latest answered, for repeated requests
  nav::Twist last_command;
  TimeMs last_command_sent = std::numeric_limits<TimeMs>::min() / 2;
  RobotStatus last_status{.stamp = std::numeric_limits<TimeMs>::min() / 2};
};

RobotNode::RobotNode(dds::Node& node, RobotInputs& inputs, const TravelOracle& oracle,
                     nav::GlobalPlanner& planner, dialog::KnowledgeBase& kb, RobotConfig config, TimeMs now)
    : impl_(std::make_unique<Impl>(node, inputs, oracle, planner, kb, std::move(config), now)) {}

RobotNode::~RobotNode() = default;

const std::string& RobotNode::id() const { return impl_->config.id; }
void RobotNode::step(TimeMs now) { impl_->step(now); }
void RobotNode::dialogStep(TimeMs now) { impl_->dialogStep(now); }
void RobotNode::halt(TimeMs now) { impl_->sendCommand({}, now, true); }

ScanStats RobotNode::takeScanStats() {
  const ScanStats out = impl_->scan_stats;
  impl_->scan_stats.age_max = 0;
  impl_->scan_stats.cpu_max_ms = 0.0;
  return out;
}

}  // namespace cobot::robot
