#include "robot/executive/navigator.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace cobot::executive {

void NavigatorOptions::validate() const {
  follower.validate();
  stop.validate();
  if (max_step <= 0) throw std::invalid_argument("max_step must be positive");
  if (scan_max_age <= 0) throw std::invalid_argument("scan_max_age must be positive");
  if (stall_after <= 0) throw std::invalid_argument("stall_after must be positive");
  if (max_stall_replans < 0) throw std::invalid_argument("max_stall_replans must not be negative");
  if (give_up_blocked_after <= 0) throw std::invalid_argument("give_up_blocked_after must be positive");
}

Navigator::Navigator(navigation::GlobalPlanner& planner, NavigatorOptions options)
    : planner_(planner), options_(options), monitor_(options.stop.replan_after) {
  options_.validate();
}

void Navigator::plan(const Pose2& pose, const std::vector<navigation::Circle>& obstacles) {
  auto result = planner_.plan(pose, goal_, obstacles);
  if (auto* p = std::get_if<navigation::Plan>(&result)) {
    follower_.emplace(p->points, p->goal_heading, options_.follower);
    state_.state = NavFeedback::State::Working;
    return;
  }
  const auto& failure = std::get<navigation::PlanFailure>(result);
  if (!obstacles.empty()) return;  // no way around the blockage yet: keep waiting for it to clear
  follower_.reset();
  state_.state = NavFeedback::State::Failed;
  state_.reason = std::string(navigation::toString(failure.error)) + ": " + failure.reason;
}

NavigatorStep Navigator::update(const Directive& directive, const Pose2& pose, TimeMs now,
                                const navigation::LaserScan* scan, TimeMs scan_stamp) {
  const TimeMs step_ms = last_update_ ? std::clamp<TimeMs>(now - *last_update_, 0, options_.max_step) : 0;
  last_update_ = now;
  NavigatorStep out;
  if (directive.kind != Directive::Kind::Navigate) {
    goal_id_ = 0;
    follower_.reset();
    return out;
  }
  if (directive.goal_id != goal_id_) {
    goal_id_ = directive.goal_id;
    goal_ = directive.goal;
    state_ = {goal_id_, NavFeedback::State::Working, ""};
    monitor_.reset();
    blocked_since_.reset();
    plan(pose, {});
    best_remaining_ = std::numeric_limits<double>::infinity();
    progress_at_ = now;
    stall_replans_ = 0;
  }
  out.feedback = state_;
  if (!follower_ || state_.state != NavFeedback::State::Working) return out;

  const navigation::FollowerOutput follow = follower_->update(pose, static_cast<double>(step_ms) / kSecondMs);
  out.remaining = follow.remaining;
  if (follow.arrived) {
    state_.state = NavFeedback::State::Arrived;
    out.feedback = state_;
    return out;
  }
  const bool fresh = scan && now - scan_stamp <= options_.scan_max_age;
  const WallGrid& walls = planner_.clearanceMap().wallGrid();
  const navigation::KnownWalls known{walls, pose};
  const navigation::AheadCheck ahead =
      fresh ? navigation::checkAhead(*scan, follow.command, options_.stop, &known) : navigation::AheadCheck{};
  // Stopped for something: go on only once the way is clear by the resume distance.
  const bool blocked = ahead.blocked || (held_ && ahead.gap && *ahead.gap < options_.stop.resume_distance);
  held_ = blocked;
  switch (monitor_.update(now, blocked)) {
    case navigation::StopAction::Go: out.command = follow.command; break;
    case navigation::StopAction::Wait:
      follower_->resetMotion();
      out.blocked = true;
      break;
    case navigation::StopAction::Replan:
      ++replans_;
      monitor_.reset();
      plan(pose, navigation::blockageObstacles(*scan, follow.command, pose, options_.stop, &walls));
      if (follower_) follower_->resetMotion();
      out.blocked = true;
      break;
  }
  watchStall(pose, now, follow.remaining, out);
  watchBlockage(now, out);
  out.feedback = state_;
  return out;
}

void Navigator::watchBlockage(TimeMs now, NavigatorStep& out) {
  if (!out.blocked) {
    blocked_since_.reset();
    return;
  }
  if (!blocked_since_) blocked_since_ = now;
  if (now - *blocked_since_ < options_.give_up_blocked_after || state_.state != NavFeedback::State::Working) return;
  follower_.reset();
  state_.state = NavFeedback::State::Failed;
  state_.reason = "blocked by an obstacle ahead for " + std::to_string(options_.give_up_blocked_after / kSecondMs) +
                  " s, with no way around it";
  out.command = {};
}

void Navigator::watchStall(const Pose2& pose, TimeMs now, double remaining, NavigatorStep& out) {
  constexpr double kProgress = 0.2;  // m
  if (out.blocked || remaining < best_remaining_ - kProgress) {
    best_remaining_ = std::min(best_remaining_, remaining);
    progress_at_ = now;
    return;
  }
  if (now - progress_at_ < options_.stall_after) return;
  if (stall_replans_ >= options_.max_stall_replans) {
    follower_.reset();
    state_.state = NavFeedback::State::Failed;
    state_.reason = "no progress towards the goal for " +
                    std::to_string((options_.max_stall_replans + 1) * options_.stall_after / kSecondMs) + " s";
    out.command = {};
    return;
  }
  ++stall_replans_;
  ++replans_;
  plan(pose, {});
  if (follower_) follower_->resetMotion();
  best_remaining_ = std::numeric_limits<double>::infinity();
  progress_at_ = now;
}

}  // namespace cobot::executive
