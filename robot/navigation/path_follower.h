// Path following for an omnidirectional base: a carrot (pure pursuit) on the planned
// polyline, a lookahead ahead of the robot's projection on it, with velocity and acceleration
// limits; it slows down to stop at the goal, turns to the goal heading, and reports the
// distance left and arrival within tolerance. Pure: the caller passes the pose estimate and
// the time step.
#pragma once

#include "common/geometry.h"

#include <vector>

namespace cobot::navigation {

// A velocity command in the robot's frame.
struct Twist {
  double vx = 0.0;     // m/s forward
  double vy = 0.0;     // m/s to the left
  double omega = 0.0;  // rad/s counter-clockwise
  bool operator==(const Twist&) const = default;
};

struct FollowerOptions {
  double max_speed = 0.75;          // m/s
  double max_accel = 0.5;           // m/s^2, also the braking used to stop at the goal
  double max_omega = 1.5;           // rad/s
  double max_alpha = 3.0;           // rad/s^2
  double lookahead = 0.4;           // m along the path ahead of the robot's projection, at full speed
  double min_lookahead = 0.1;       // m, at rest (the lookahead scales with speed in between)
  double corner_tolerance = 0.05;   // m the robot may drift off a corner: sets the corner speed
  double goal_tolerance = 0.05;     // m
  double heading_tolerance = 0.05;  // rad
  double heading_gain = 2.0;        // 1/s: omega per radian of heading error
  double position_gain = 1.5;       // 1/s: speed per metre to the goal on the final approach
  // Face the direction of travel (the laser looks ahead) until this close to the goal, then
  // turn to the goal heading.
  double face_goal_within = 1.0;  // m

  void validate() const;  // throws std::invalid_argument naming the bad field
};

struct FollowerOutput {
  Twist command;
  double remaining = 0.0;  // m along the path to the goal
  bool arrived = false;    // within goal and heading tolerance; the command is zero
};

class PathFollower {
 public:
  // `path`: polyline from (about) the robot's position to the goal; at least one point.
  PathFollower(std::vector<Vec2> path, double goal_heading, FollowerOptions options = {});

  // One control step: `pose` is the current estimate, `dt` the time since the last step (s).
  FollowerOutput update(const Pose2& pose, double dt);

  // Forget the last command (after the base was stopped from outside, e.g. obstacle stop), so
  // acceleration limits start again from rest.
  void resetMotion() { last_velocity_ = Vec2::Zero(), last_omega_ = 0.0; }

  const std::vector<Vec2>& path() const { return path_; }
  double goalHeading() const { return goal_heading_; }

 private:
  Vec2 pointAt(double s) const;           // the point at arc length s
  double projectionAhead(const Vec2& p);  // arc length of p's projection, moves forward only
  double brakingDecel() const;
  double cornerSpeed(double s) const;  // speed limit from the corners ahead of arc length s

  std::vector<Vec2> path_;
  std::vector<double> arc_;  // arc length at each vertex
  double goal_heading_;
  FollowerOptions options_;
  double progress_ = 0.0;              // arc length of the last projection
  Vec2 last_velocity_ = Vec2::Zero();  // world frame
  double last_omega_ = 0.0;
};

}  // namespace cobot::navigation
