#include "sim/world/base.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cobot::sim {

void BaseLimits::validate() const {
  if (!(max_speed > 0.0)) throw std::invalid_argument("base.max_speed must be positive");
  if (!(max_omega > 0.0)) throw std::invalid_argument("base.max_omega must be positive");
  if (!(max_accel > 0.0)) throw std::invalid_argument("base.max_accel must be positive");
  if (!(max_alpha > 0.0)) throw std::invalid_argument("base.max_alpha must be positive");
  if (!(radius > 0.0)) throw std::invalid_argument("base.radius must be positive");
}

Twist clampToLimits(const Twist& command, const BaseLimits& limits) {
  Twist out = command;
  const double speed = std::hypot(command.vx, command.vy);
  if (speed > limits.max_speed) {
    out.vx *= limits.max_speed / speed;
    out.vy *= limits.max_speed / speed;
  }
  out.omega = std::clamp(command.omega, -limits.max_omega, limits.max_omega);
  return out;
}

Twist accelerate(const Twist& current, const Twist& target, const BaseLimits& limits, double dt) {
  const Twist goal = clampToLimits(target, limits);
  Twist out;
  const double dvx = goal.vx - current.vx, dvy = goal.vy - current.vy;
  const double dv = std::hypot(dvx, dvy), dv_max = limits.max_accel * dt;
  const double f = dv > dv_max ? dv_max / dv : 1.0;
  out.vx = current.vx + f * dvx;
  out.vy = current.vy + f * dvy;
  const double dw_max = limits.max_alpha * dt;
  out.omega = current.omega + std::clamp(goal.omega - current.omega, -dw_max, dw_max);
  return out;
}

Pose2 motion(const Twist& twist, double dt) {
  const double dth = twist.omega * dt;
  // Integrating a robot-frame velocity over a rotation: sin(x)/x and (1-cos(x))/x factors.
  double s = 1.0, c = 0.0;
  if (std::abs(dth) > 1e-9) {
    s = std::sin(dth) / dth;
    c = (1.0 - std::cos(dth)) / dth;
  }
  const double dx = twist.vx * dt, dy = twist.vy * dt;
  return {s * dx - c * dy, c * dx + s * dy, dth};
}

}  // namespace cobot::sim
