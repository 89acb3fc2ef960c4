#include "robot/core/robot_controller.h"

#include "common/log.h"
#include "common/text.h"
#include "common/throttle.h"
#include "robot/dialog/parser.h"

#include <algorithm>
#include <ctime>
#include <deque>
#include <limits>
#include <mutex>
#include <numbers>

namespace cobot::robot {

namespace {

navigation::LaserScan toScan(const localization::ScanData& in) {
  return {in.angle_min, in.angle_increment, in.range_min, in.range_max, in.ranges};
}

double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

std::string nearestPlace(const Map& map, const Vec2& p) {
  const Place* best = nullptr;
  for (const auto& place : map.places())
    if (!best || (place.pose.position() - p).squaredNorm() < (best->pose.position() - p).squaredNorm()) best = &place;
  return best ? best->id : "";
}

constexpr std::size_t kRememberedPoseReplies = 32;

}  // namespace

struct RobotController::Impl final : dialog::SchedulingAgent {
  Impl(const TravelOracle& oracle, navigation::GlobalPlanner& planner, dialog::KnowledgeBase& kb, ServerLink& server,
       RobotConfig cfg, TimeMs now)
      : config(std::move(cfg)),
        map(oracle.map()),
        server(server),
        planner(planner),
        executive(config.id, oracle, config.executive),
        navigator(std::in_place, planner, config.navigator),
        pose(config.pose_source == PoseSourceKind::Localization
                 ? makeLocalizerPose(map, config.start, now, config.localizer)
                 : makeOdometryPose(config.start)),
        handler(*this, map, config.handler),
        manager(
            kb, handler, [this] { return exchangeContext(); }, config.dialog) {
    context.robot = config.id;
    context.here = nearestPlace(map, config.start.position());
    if (config.intent_model) manager.useIntentModel(config.intent_model);
  }

  // ---- control ----

  ControlOutputs step(TimeMs now, ControlInputs in) {
    ControlOutputs out;
    for (const auto& s : in.schedules) {
      if (executive.setSchedule(s, now))
        log::info("{}: schedule revision {} ({} tasks)", config.id, s.revision, s.tasks.size());
      else if (s.revision > now + executive::Executive::kMaxRevisionLead)
        log::warn("{}: refused schedule revision {}: far ahead of the fleet clock (a forgery or a broken server)",
                  config.id, s.revision);
    }
    // All the odometry first: the pose source keeps seconds of it and takes each scan's pose
    // from the odometry around its stamp.
    for (const auto& o : in.odometry) pose->addOdometry(o.pose, o.stamp);
    localizeScans(in.scans, now);
    for (const auto& r : in.set_pose) out.set_pose_replies.push_back(answerSetPose(r, now));

    const Exchange exchanged = takeExchange();
    executive.setInDialog(exchanged.in_dialog, now);
    for (int i = 0; i < exchanged.responses; ++i) executive.respond(now);
    if (exchanged.hand_over && !executive.completeCarriedDelivery(now))
      log::warn("{}: the owner said they got the delivery, but it was no longer on board", config.id);

    const Pose2 here = pose->pose();
    const executive::Directive directive = executive.tick(now, here, feedback);
    const executive::NavigatorStep nav =
        navigator->update(directive, here, now, have_scan ? &last_scan : nullptr, last_scan_stamp);
    if (nav.feedback.state == executive::NavFeedback::State::Failed && feedback.state != nav.feedback.state)
      log::warn("{}: navigation to {} failed: {}", config.id, directive.place, nav.feedback.reason);
    feedback = nav.feedback;
    blocked = nav.blocked;
    out.command = command(nav.command, now);

    for (auto& e : executive.takeEvents()) {
      if (e.kind != TaskEventKind::ActionProgress)
        log::info("{}: task {} {} {}", config.id, e.task_id, toString(e.kind), e.detail);
      out.events.push_back(std::move(e));
    }
    for (auto& text : executive.takeUtterances()) out.say.push_back(said(std::move(text), "executing", false));

    const executive::ExecutionStatus s = executive.status();
    out.status = status(s, here, now);
    std::lock_guard lock(exchange_mutex);
    context.current = s.task;
    context.carrying = !s.carried.empty();
    context.here = nearestPlace(map, here.position());
    asking = s.asking;
    return out;
  }

  void localizeScans(const std::vector<localization::ScanData>& scans, TimeMs now) {
    for (std::size_t i = 0; i < scans.size(); ++i) {
      const auto& scan = scans[i];
      const TimeMs age = now - scan.stamp;
      if (age > config.scan_late_after && i + 1 < scans.size()) {  // stale, and a newer one is here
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
  }

  SetPoseReply answerSetPose(const SetPoseRequest& r, TimeMs now) {
    const auto same = [&](const auto& a) {
      return a.first.client_id == r.client_id && a.first.request_id == r.request_id;
    };
    SetPoseReply reply{r.client_id, r.request_id, config.id};
    if (auto it = std::find_if(pose_replies.begin(), pose_replies.end(), same); it != pose_replies.end()) {
      if (it->first == r) return it->second;
      reply.status = ReplyStatus::Invalid;
      reply.reason = "request id reused with different content";
      return reply;
    }
    if (auto why = checkGivenPose(map, r.pose, r.sigma_xy, r.sigma_theta)) {
      reply.status = ReplyStatus::Invalid;
      reply.reason = *why;
      log::warn("{}: refused a set-pose from {}: {}", config.id, r.client_id, *why);
    } else {
      const Pose2 before = pose->pose();
      pose->setPose(r.pose, now, r.sigma_xy, r.sigma_theta);
      navigator.emplace(planner, config.navigator);  // the old plan started where the robot wrongly thought it was
      reply.pose = pose->pose();
      log::info("{}: pose set to ({:.2f}, {:.2f}, {:.1f} deg) by {}; was ({:.2f}, {:.2f}, {:.1f} deg)", config.id,
                r.pose.x, r.pose.y, r.pose.theta * 180.0 / std::numbers::pi, r.client_id, before.x, before.y,
                before.theta * 180.0 / std::numbers::pi);
    }
    pose_replies.emplace_back(r, reply);
    if (pose_replies.size() > kRememberedPoseReplies) pose_replies.pop_front();
    return reply;
  }

  std::optional<navigation::Twist> command(const navigation::Twist& v, TimeMs now) {
    if (v == last_command && now - last_command_sent < config.command_period) return std::nullopt;
    last_command = v;
    last_command_sent = now;
    return v;
  }

  RobotMode mode(const executive::ExecutionStatus& s) const {
    if (executive.inDialog()) return RobotMode::InDialog;
    if (pose->lost()) return RobotMode::Lost;
    if (blocked) return RobotMode::Blocked;
    return s.task ? RobotMode::Executing : RobotMode::Idle;
  }

  std::optional<RobotStatus> status(const executive::ExecutionStatus& s, const Pose2& here, TimeMs now) {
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
    if (!changed && now - last_status.stamp < config.status_period) return std::nullopt;
    status.eta = executive.eta(now, here);
    last_status = status;
    return status;
  }

  Utterance said(std::string text, std::string state, bool end) const {
    if (!text.empty()) log::info("{} says: {}", config.id, text);
    return {.text = std::move(text), .state = std::move(state), .end_of_dialog = end};
  }

  // ---- dialog ----

  std::vector<Utterance> dialogStep(TimeMs now, std::vector<Heard> heard) {
    std::vector<Utterance> out;
    for (const Heard& h : heard) {
      const std::size_t first = out.size();
      hear(h, now, out);
      if (!h.utterance) continue;
      if (out.size() == first) out.push_back(said("", std::string(dialog::toString(manager.state())), false));
      for (std::size_t i = first; i < out.size(); ++i) {
        out[i].to = h.speaker;
        out[i].in_reply_to = h.utterance;
      }
      out.back().reply_complete = true;
    }
    const std::size_t ticked = out.size();
    add(out, manager.tick(now));
    for (std::size_t i = ticked; i < out.size(); ++i) out[i].to = conversation_with;
    const bool active = manager.active();
    if (!active) conversation_with.clear();
    std::lock_guard lock(exchange_mutex);
    if (active != exchange.in_dialog) log::info("{}: {} dialog", config.id, active ? "in" : "out of");
    exchange.in_dialog = active;
    return out;
  }

  // One thing heard: its lines onto `out`.
  void hear(const Heard& h, TimeMs now, std::vector<Utterance>& out) {
    if (!h.nbest.empty()) log::info("{} hears {}: {}", config.id, h.speaker, h.nbest.front().text);
    if (!h.speak_button && !h.nbest.empty() && !manager.active() && answersAsk(h)) {
      {
        std::lock_guard lock(exchange_mutex);
        ++exchange.responses;
      }
      out.push_back(said("Thank you.", "executing", false));
      return;
    }
    if (manager.active() && h.speaker != conversation_with) {
      out.push_back(said("Sorry, I am talking with someone else right now. Please ask me again in a moment.",
                         std::string(dialog::toString(manager.state())), false));
      return;
    }
    // A press, or words that would start a dialog, only as often as the speak policy allows.
    if ((h.speak_button || (!manager.active() && !h.nbest.empty())) && !speak_gate.admit(h.speaker, now)) {
      if (std::uint64_t held = 0; ignored_presses.admit("speak", held))
        log::info("{}: Speak from '{}' ignored: too soon after the last one{}", config.id, h.speaker,
                  log::heldBack(held));
      return;
    }
    if (h.speak_button) add(out, manager.start(now));
    if (h.nbest.size() == 1) add(out, manager.hear(h.nbest.front().text, now));
    if (h.nbest.size() > 1) add(out, manager.hear(h.nbest, now));
    if (manager.active()) conversation_with = h.speaker;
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

  void add(std::vector<Utterance>& out, const dialog::DialogStep& step) const {
    const std::string state(dialog::toString(step.state));
    for (std::size_t i = 0; i < step.say.size(); ++i)
      out.push_back(said(step.say[i], state, step.ended && i + 1 == step.say.size()));
    if (step.ended && step.say.empty()) out.push_back(said("", state, true));
  }

  dialog::RobotContext exchangeContext() {
    std::lock_guard lock(exchange_mutex);
    return context;
  }

  // ---- the scheduling agent (dialog) ----

  dialog::BookResult book(const Task& task, dialog::BookingMode mode, const std::string& robot) override {
    auto result = server.book(task, mode, robot);
    if (result.success) log::info("{}: booked task {} for {}", config.id, result.task_id, task.owner_name);
    return result;
  }

  dialog::CancelResult cancelCurrent(const std::string& robot, const std::string& requester,
                                     const std::string& pin) override {
    return server.cancelCurrent(robot, requester, pin);
  }

  // The delivery on board is the owner's to take: handed over at the next control step.
  dialog::CompleteResult completeCarriedDelivery(const std::string&, const std::string& requester) override {
    std::lock_guard lock(exchange_mutex);
    if (!context.current || !context.carrying) return {dialog::CompleteStatus::NothingCarried, ""};
    if (!equalsIgnoringAsciiCase(requester, context.current->owner_name))
      return {dialog::CompleteStatus::NotOwner, "the delivery is for " + context.current->owner_name};
    exchange.hand_over = true;
    return {dialog::CompleteStatus::Completed, ""};
  }

  // What the dialog tells the control step, taken by it.
  struct Exchange {
    bool in_dialog = false;
    int responses = 0;       // asks answered
    bool hand_over = false;  // the owner took the carried delivery
  };
  Exchange takeExchange() {
    std::lock_guard lock(exchange_mutex);
    Exchange taken = exchange;
    exchange.responses = 0;
    exchange.hand_over = false;
    return taken;
  }

  RobotConfig config;
  const Map& map;
  ServerLink& server;
  navigation::GlobalPlanner& planner;
  executive::Executive executive;
  std::optional<executive::Navigator> navigator;  // always set; a pose reset makes a fresh one
  std::unique_ptr<PoseSource> pose;
  dialog::RequestHandler handler;
  dialog::DialogManager manager;
  dialog::SpeakGate speak_gate{config.speak};  // dialog
  log::Throttle ignored_presses;
  std::string conversation_with;  // the speaker of the conversation going on (dialog)

  // Control <-> dialog.
  std::mutex exchange_mutex;
  Exchange exchange;
  dialog::RobotContext context;  // for the dialog, from the control step
  bool asking = false;

  // Control state.
  ScanStats scan_stats;
  navigation::LaserScan last_scan;
  TimeMs last_scan_stamp = 0;
  bool have_scan = false;
  executive::NavFeedback feedback;
  bool blocked = false;
  std::deque<std::pair<SetPoseRequest, SetPoseReply>> pose_replies;  // the latest answered, for repeated requests
  navigation::Twist last_command;
  TimeMs last_command_sent = std::numeric_limits<TimeMs>::min() / 2;
  RobotStatus last_status{.stamp = std::numeric_limits<TimeMs>::min() / 2};
};

RobotController::RobotController(const TravelOracle& oracle, navigation::GlobalPlanner& planner,
                                 dialog::KnowledgeBase& kb, ServerLink& server, RobotConfig config, TimeMs now)
    : impl_(std::make_unique<Impl>(oracle, planner, kb, server, std::move(config), now)) {}

RobotController::~RobotController() = default;

const RobotConfig& RobotController::config() const { return impl_->config; }

ControlOutputs RobotController::step(TimeMs now, ControlInputs inputs) { return impl_->step(now, std::move(inputs)); }

std::vector<Utterance> RobotController::dialogStep(TimeMs now, std::vector<Heard> heard) {
  return impl_->dialogStep(now, std::move(heard));
}

ScanStats RobotController::takeScanStats() {
  const ScanStats out = impl_->scan_stats;
  impl_->scan_stats.age_max = 0;
  impl_->scan_stats.cpu_max_ms = 0.0;
  return out;
}

}  // namespace cobot::robot
