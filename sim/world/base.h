// The omnidirectional base: velocity commands in the robot frame, limited in speed and
// acceleration, and its motion over a short interval.
#pragma once

#include "common/geometry.h"

namespace cobot::sim {

struct Twist {
  double vx = 0.0;  // m/s, robot frame
  double vy = 0.0;
  double omega = 0.0;  // rad/s
  bool operator==(const Twist&) const = default;
};

struct BaseLimits {
  double max_speed = 0.8;  // m/s, norm of (vx, vy)
  double max_omega = 1.5;  // rad/s
  double max_accel = 1.0;  // m/s^2, norm of the change of (vx, vy)
  double max_alpha = 3.0;  // rad/s^2
  double radius = 0.25;    // round footprint, metres

  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

// The command clamped to the velocity limits (direction of travel kept).
Twist clampToLimits(const Twist& command, const BaseLimits& limits);
// The velocity after dt seconds of driving from `current` toward `target` (clamped to the
// limits) as fast as the acceleration limits allow.
Twist accelerate(const Twist& current, const Twist& target, const BaseLimits& limits, double dt);
// The motion over dt seconds at constant twist, in the robot's frame at its start (exact arc).
Pose2 motion(const Twist& twist, double dt);

}  // namespace cobot::sim
