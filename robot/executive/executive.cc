#include "robot/executive/executive.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace cobot::executive {

void ExecutiveOptions::validate() const {
  if (ask_timeout <= 0) throw std::invalid_argument("ask_timeout must be positive");
  if (speak_duration < 0) throw std::invalid_argument("speak_duration must not be negative");
}

Executive::Executive(std::string robot, const TravelOracle& oracle, ExecutiveOptions options)
    : robot_(std::move(robot)), oracle_(oracle), options_(options) {
  options_.validate();
}

bool Executive::setSchedule(const RobotSchedule& schedule, TimeMs now) {
  if (schedule.robot != robot_ || schedule.revision > now + kMaxRevisionLead) return false;
  if (schedule_ && schedule.revision <= schedule_->revision) return false;
  schedule_ = schedule;
  next_start_check_ = 0;
  std::set<TaskId> listed;
  for (const auto& t : schedule.tasks) listed.insert(t.id);
  std::erase_if(resume_at_, [&](const auto& entry) { return !listed.count(entry.first); });
  std::erase_if(finished_, [&](TaskId id) { return !listed.count(id); });
  if (!current_) return true;
  auto it = std::find_if(schedule.tasks.begin(), schedule.tasks.end(),
                         [&](const Task& t) { return t.id == current_->task.id; });
  if (it == schedule.tasks.end()) {
    current_.reset();
    carried_.clear();
    display_.clear();
    return true;
  }
  current_->task = *it;  // planned times may have moved; the actions stay
  return true;
}

const Task* Executive::head() const {
  if (!schedule_) return nullptr;
  for (const auto& t : schedule_->tasks)
    if (!finished_.count(t.id)) return &t;
  return nullptr;
}

const Place* Executive::place(const std::string& id) const {
  const auto index = oracle_.map().indexOf(id);
  return index ? &oracle_.map().places()[*index] : nullptr;
}

std::optional<TimeMs> Executive::travel(const Vec2& from, const std::string& to) const {
  const Place* p = place(to);
  if (!p) return std::nullopt;
  return oracle_.travelTimeFromRobot(from, p->pose.position());
}

Directive Executive::tick(TimeMs now, const Pose2& pose, const NavFeedback& nav) {
  if (current_) {
    const Task* h = head();
    if (h && h->id != current_->task.id && mayPreempt()) preempt(now, h->id);
  }
  if (!current_) maybeStart(now, pose);
  if (in_dialog_) return {Directive::Kind::Hold};

  while (current_) {
    Running& r = *current_;
    if (r.index >= r.actions.size()) {
      finishTask(TaskEventKind::Completed, now, "");
      break;
    }
    const Action& a = r.actions[r.index];
    if (!r.entered) enter(r, now);
    if (!current_) break;  // entering failed the task
    const TimeMs elapsed = now - r.entered_at;
    switch (a.kind) {
      case ActionKind::Navigate:
        if (nav.goal_id == r.goal_id && nav.state == NavFeedback::State::Arrived) {
          finishAction(now, "arrived");
          continue;
        }
        if (nav.goal_id == r.goal_id && nav.state == NavFeedback::State::Failed) {
          finishTask(TaskEventKind::Failed, now, describe(a) + ": " + nav.reason);
          break;
        }
        return {Directive::Kind::Navigate, r.goal_id, a.place, place(a.place)->pose};
      case ActionKind::Ask:
        if (r.answered) {
          finishAction(now, "answered");
          continue;
        }
        if (elapsed >= options_.ask_timeout) {
          const std::string why = "no answer within " + std::to_string(options_.ask_timeout / kSecondMs) + " s";
          if (options_.on_ask_timeout == AskTimeout::Fail) {
            finishTask(TaskEventKind::Failed, now, describe(a) + ": " + why);
            break;
          }
          finishAction(now, why + ": continuing");
          continue;
        }
        return {Directive::Kind::Hold};
      case ActionKind::Speak:
        if (elapsed >= options_.speak_duration) {
          finishAction(now, "spoken");
          continue;
        }
        return {Directive::Kind::Hold};
      case ActionKind::Display: finishAction(now, "shown"); continue;
      case ActionKind::Telepresence:
        if (r.answered || now >= r.task.window_end) {
          finishAction(now, r.answered ? "session ended" : "window ended");
          continue;
        }
        return {Directive::Kind::Hold};
    }
  }
  return {Directive::Kind::Idle};
}

void Executive::maybeStart(TimeMs now, const Pose2& pose) {
  const Task* h = head();
  if (!h) return;
  std::vector<Action> actions = actionsFor(*h);
  std::size_t index = 0;
  std::string detail;
  if (auto resumed = resume_at_.find(h->id); resumed != resume_at_.end()) {
    index = std::min(resumed->second, actions.size());
    detail = "resumed at action " + std::to_string(index);
    resume_at_.erase(resumed);
  } else {
    // Leave so as to arrive at the planned start, not earlier.
    const TimeMs start = h->planned_start > 0 ? h->planned_start : h->window_start;
    if (start > now && !actions.empty()) {
      if (now < next_start_check_) return;
      const TimeMs lead = travel(pose.position(), actions.front().place).value_or(0);
      if (now + lead < start) {
        next_start_check_ = now + kSecondMs;  // travel queries are not free; a second is close enough
        return;
      }
    }
  }
  current_ = Running{*h, std::move(actions), index};
  emit(TaskEventKind::Started, now, detail);
}

void Executive::preempt(TimeMs now, TaskId for_task) {
  const Running& r = *current_;
  // Resume from the navigation that leads to the unfinished action: the robot will have moved.
  std::size_t i = std::min(r.index, r.actions.size());
  while (i > 0 && (i == r.actions.size() || r.actions[i].kind != ActionKind::Navigate)) --i;
  resume_at_[r.task.id] = i;
  emit(TaskEventKind::Preempted, now, "for task " + std::to_string(for_task));
  current_.reset();
  display_.clear();
}

void Executive::enter(Running& r, TimeMs now) {
  const Action& a = r.actions[r.index];
  if (!place(a.place)) {
    finishTask(TaskEventKind::Failed, now, describe(a) + ": unknown place '" + a.place + "'");
    return;
  }
  r.entered = true;
  r.entered_at = now;
  r.answered = false;
  switch (a.kind) {
    case ActionKind::Navigate: r.goal_id = ++next_goal_; break;
    case ActionKind::Display: display_ = a.text; break;
    case ActionKind::Ask:
    case ActionKind::Speak:
    case ActionKind::Telepresence: utterances_.push_back(a.text); break;
  }
  emit(TaskEventKind::ActionProgress, now, "started");
}

void Executive::finishAction(TimeMs now, const std::string& detail) {
  Running& r = *current_;
  const Action& a = r.actions[r.index];
  if (a.kind == ActionKind::Ask && a.ask == AskKind::Load) carried_.push_back(a.object);
  if (a.kind == ActionKind::Ask && a.ask == AskKind::Unload) {
    auto it = std::find(carried_.begin(), carried_.end(), a.object);
    if (it != carried_.end()) carried_.erase(it);
  }
  emit(TaskEventKind::ActionProgress, now, detail);
  ++r.index;
  r.entered = false;
}

void Executive::finishTask(TaskEventKind kind, TimeMs now, const std::string& detail) {
  emit(kind, now, detail);
  finished_.insert(current_->task.id);
  current_.reset();
  carried_.clear();
  display_.clear();
}

void Executive::emit(TaskEventKind kind, TimeMs now, const std::string& detail) {
  const Running& r = *current_;
  TaskEvent e;
  e.robot = robot_;
  e.task_id = r.task.id;
  e.kind = kind;
  e.action_index = static_cast<int>(r.index);
  if (r.index < r.actions.size()) e.action = describe(r.actions[r.index]);
  e.detail = detail;
  e.stamp = now;
  events_.push_back(std::move(e));
}

bool Executive::respond(TimeMs now) {
  if (!current_ || !current_->entered || current_->index >= current_->actions.size()) return false;
  const ActionKind kind = current_->actions[current_->index].kind;
  if (kind != ActionKind::Ask && kind != ActionKind::Telepresence) return false;
  current_->answered = true;
  return true;
}

bool Executive::completeCarriedDelivery(TimeMs now) {
  if (!current_ || carried_.empty()) return false;
  finishTask(TaskEventKind::Completed, now, "delivered on the spot: the owner took it");
  return true;
}

void Executive::setInDialog(bool in_dialog, TimeMs now) {
  if (in_dialog == in_dialog_) return;
  in_dialog_ = in_dialog;
  if (in_dialog) {
    dialog_since_ = now;
  } else if (current_ && current_->entered) {
    current_->entered_at += now - dialog_since_;  // a dialog does not use up an ask's time
  }
}

ExecutionStatus Executive::status() const {
  ExecutionStatus s;
  s.carried = carried_;
  if (schedule_) s.schedule_revision = schedule_->revision;
  if (!current_) return s;
  const Running& r = *current_;
  s.task = r.task;
  s.action_index = static_cast<int>(r.index);
  if (r.index >= r.actions.size()) return s;
  const Action& a = r.actions[r.index];
  s.action = std::string(toString(a.kind));
  s.destination = a.place;
  s.asking = r.entered && (a.kind == ActionKind::Ask || a.kind == ActionKind::Telepresence);
  return s;
}

TimeMs Executive::eta(TimeMs now, const Pose2& pose) const {
  if (!current_) return 0;
  const Running& r = *current_;
  TimeMs t = now;
  Vec2 at = pose.position();
  for (std::size_t i = r.index; i < r.actions.size(); ++i) {
    const Action& next = r.actions[i];
    const TimeMs spent = i == r.index && r.entered ? now - r.entered_at : 0;
    switch (next.kind) {
      case ActionKind::Navigate: {
        auto leg = travel(at, next.place);
        if (!leg) return 0;
        t += *leg;
        at = place(next.place)->pose.position();
        break;
      }
      case ActionKind::Ask: t += std::max<TimeMs>(0, options_.ask_timeout - spent); break;
      case ActionKind::Speak: t += std::max<TimeMs>(0, options_.speak_duration - spent); break;
      case ActionKind::Display: break;
      case ActionKind::Telepresence: t = std::max(t, r.task.window_end); break;
    }
  }
  return t;
}

std::vector<TaskEvent> Executive::takeEvents() { return std::exchange(events_, {}); }
std::vector<std::string> Executive::takeUtterances() { return std::exchange(utterances_, {}); }

}  // namespace cobot::executive
