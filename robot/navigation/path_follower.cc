#include "robot/navigation/path_follower.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cobot::navigation {
namespace {

// Clamps the change from `last` to `want` to at most `step` in norm.
Vec2 limitChange(const Vec2& last, const Vec2& want, double step) {
  const Vec2 d = want - last;
  const double n = d.norm();
  return n <= step ? want : Vec2(last + d * (step / n));
}

double limitChange(double last, double want, double step) { return std::clamp(want, last - step, last + step); }

}  // namespace

void FollowerOptions::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("FollowerOptions: ") + what);
  };
  require(max_speed > 0, "max_speed must be positive");
  require(max_accel > 0, "max_accel must be positive");
  require(max_omega > 0, "max_omega must be positive");
  require(max_alpha > 0, "max_alpha must be positive");
  require(lookahead > 0, "lookahead must be positive");
  require(min_lookahead > 0 && min_lookahead <= lookahead, "min_lookahead must be in (0, lookahead]");
  require(corner_tolerance > 0, "corner_tolerance must be positive");
  require(goal_tolerance > 0, "goal_tolerance must be positive");
  require(heading_tolerance > 0, "heading_tolerance must be positive");
  require(heading_gain > 0, "heading_gain must be positive");
  require(position_gain > 0, "position_gain must be positive");
  require(face_goal_within >= 0, "face_goal_within must not be negative");
}

PathFollower::PathFollower(std::vector<Vec2> path, double goal_heading, FollowerOptions options)
    : path_(std::move(path)), goal_heading_(goal_heading), options_(options) {
  options_.validate();
  if (path_.empty()) throw std::invalid_argument("PathFollower: empty path");
  arc_.assign(path_.size(), 0.0);
  for (std::size_t i = 1; i < path_.size(); ++i) arc_[i] = arc_[i - 1] + (path_[i] - path_[i - 1]).norm();
}

Vec2 PathFollower::pointAt(double s) const {
  if (s <= 0.0) return path_.front();
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
  if (it == arc_.end()) return path_.back();
  const std::size_t i = static_cast<std::size_t>(it - arc_.begin());  // arc_[i-1] <= s < arc_[i]
  const double t = (s - arc_[i - 1]) / (arc_[i] - arc_[i - 1]);
  return path_[i - 1] + t * (path_[i] - path_[i - 1]);
}

double PathFollower::projectionAhead(const Vec2& p) {
  // Only a window ahead of the last projection, so a path that passes near itself later does
  // not pull the carrot forward.
  const double window = progress_ + options_.lookahead + 2.0;
  double best_s = progress_;
  double best_d = (pointAt(progress_) - p).norm();
  for (std::size_t i = 1; i < path_.size() && arc_[i - 1] <= window; ++i) {
    if (arc_[i] < progress_) continue;
    const Segment seg{path_[i - 1], path_[i]};
    const Vec2 q = closestPointOnSegment(p, seg);
    const double s = arc_[i - 1] + (q - path_[i - 1]).norm();
    const double d = (q - p).norm();
    if (s >= progress_ && d < best_d) {
      best_d = d;
      best_s = s;
    }
  }
  progress_ = best_s;
  return best_s;
}

// Braking a little below the acceleration limit leaves the limiter room to follow the
// stopping curve on discrete steps instead of running past the goal.
double PathFollower::brakingDecel() const { return 0.8 * options_.max_accel; }

double PathFollower::cornerSpeed(double s) const {
  // Turning the velocity by phi at speed v takes 2 v sin(phi/2) / a seconds, over which the
  // robot drifts off the corner by about v^2 sin(phi/2) / a: keep that within the tolerance.
  const double a = brakingDecel();
  const double horizon = options_.max_speed * options_.max_speed / (2.0 * a);
  double limit = options_.max_speed;
  for (std::size_t i = 1; i + 1 < path_.size() && arc_[i] - s <= horizon; ++i) {
    if (arc_[i] < s) continue;
    const Vec2 in = path_[i] - path_[i - 1], next = path_[i + 1] - path_[i];
    if (in.norm() < 1e-9 || next.norm() < 1e-9) continue;
    const double phi = std::acos(std::clamp(in.normalized().dot(next.normalized()), -1.0, 1.0));
    if (phi < 1e-3) continue;
    const double v_corner = std::sqrt(a * options_.corner_tolerance / std::max(std::sin(phi / 2), 1e-3));
    limit = std::min(limit, std::sqrt(v_corner * v_corner + 2.0 * a * (arc_[i] - s)));
  }
  return limit;
}

FollowerOutput PathFollower::update(const Pose2& pose, double dt) {
  const Vec2 p = pose.position();
  const Vec2 goal = path_.back();
  const double total = arc_.back();
  const double s = projectionAhead(p);
  const double to_goal = (goal - p).norm();

  FollowerOutput out;
  out.remaining = (pointAt(s) - p).norm() + (total - s);
  const double heading_error = normalizeAngle(goal_heading_ - pose.theta);

  // Translation: towards the carrot, at a speed that can still stop at the goal.
  Vec2 want = Vec2::Zero();
  if (to_goal > options_.goal_tolerance) {
    // The carrot comes closer as the robot slows (for a corner), so it cuts the corner less.
    const double lookahead =
        std::max(options_.min_lookahead, options_.lookahead * last_velocity_.norm() / options_.max_speed);
    const Vec2 carrot = out.remaining <= lookahead ? goal : pointAt(s + lookahead);
    const Vec2 dir = carrot - p;
    const double speed = std::min(
        {cornerSpeed(s), std::sqrt(2.0 * brakingDecel() * out.remaining), options_.position_gain * out.remaining});
    if (dir.norm() > 1e-9) want = dir.normalized() * speed;
    // Pull back onto the path: the carrot alone corrects an overshoot only over a lookahead.
    want += options_.position_gain * (pointAt(s) - p);
    if (want.norm() > speed) want *= speed / want.norm();
  }
  const Vec2 v = limitChange(last_velocity_, want, options_.max_accel * dt);
  // Arrived only once the base can be stopped within one step's acceleration.
  if (to_goal <= options_.goal_tolerance && std::abs(heading_error) <= options_.heading_tolerance &&
      last_velocity_.norm() <= options_.max_accel * dt) {
    resetMotion();
    out.arrived = true;
    out.remaining = to_goal;
    return out;
  }

  // Rotation: face the way we go until near the goal, then the goal heading.
  double target = goal_heading_;
  if (to_goal > options_.face_goal_within && want.norm() > 1e-6) target = std::atan2(want.y(), want.x());
  const double error = normalizeAngle(target - pose.theta);
  double omega = std::clamp(options_.heading_gain * error, -options_.max_omega, options_.max_omega);
  const double brake = std::sqrt(2.0 * options_.max_alpha * std::abs(error));
  omega = std::clamp(omega, -brake, brake);
  omega = limitChange(last_omega_, omega, options_.max_alpha * dt);

  last_velocity_ = v;
  last_omega_ = omega;
  const double c = std::cos(pose.theta), sn = std::sin(pose.theta);
  out.command = {c * v.x() + sn * v.y(), -sn * v.x() + c * v.y(), omega};
  return out;
}

}  // namespace cobot::navigation
