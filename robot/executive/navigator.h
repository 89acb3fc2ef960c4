// Carries out the executive's Navigate directives: a global plan (GlobalPlanner) from the pose
// to the goal, followed by the PathFollower, with the obstacle stop on the latest laser scan:
// something within stopping distance ahead stops the robot, which waits; a blockage that
// stays (BlockageMonitor) is planned around from where the robot stands. A goal the planner
// cannot reach fails with the planner's reason. Pure: pose, scan and `now` come in, a velocity
// command goes out.
#pragma once

#include "common/geometry.h"
#include "common/time.h"
#include "robot/executive/executive.h"
#include "robot/navigation/obstacle_stop.h"
#include "robot/navigation/path_follower.h"
#include "robot/navigation/planner.h"

#include <cstdint>
#include <optional>
#include <string>

namespace cobot::executive {

struct NavigatorOptions {
  navigation::FollowerOptions follower;
  navigation::ObstacleStopOptions stop;
  TimeMs max_step = 200;       // ms: a longer gap between updates is taken as this (a stalled clock)
  TimeMs scan_max_age = 1000;  // ms: an older scan does not count for the obstacle stop
  // No progress (0.2 m less to go) for this long while not stopped for an obstacle: plan again
  // from where the robot is; after max_stall_replans such plans the navigation fails with a
  // reason instead of hanging (a robot wedged against a wall corner, a follower that circles).
  TimeMs stall_after = 30 * kSecondMs;
  int max_stall_replans = 3;
  // Stopped for an obstacle this long without a way around it (someone standing in a door, a
  // corridor closed off): the navigation fails with a reason, so the schedule can move on.
  TimeMs give_up_blocked_after = 120 * kSecondMs;
  void validate() const;  // throws std::invalid_argument naming the bad field
};

struct NavigatorStep {
  navigation::Twist command;
  NavFeedback feedback;
  bool blocked = false;    // stopped by an obstacle ahead
  double remaining = 0.0;  // m along the path
};

class Navigator {
 public:
  // `planner` must outlive the navigator; it may be shared by navigators updated one at a time.
  Navigator(navigation::GlobalPlanner& planner, NavigatorOptions options = {});

  // Carries out `directive` from `pose` at `now`: a new goal id plans anew (from the current
  // pose), any other directive than Navigate stops the robot.
  NavigatorStep update(const Directive& directive, const Pose2& pose, TimeMs now,
                       const navigation::LaserScan* scan = nullptr, TimeMs scan_stamp = 0);
  int replans() const { return replans_; }

 private:
  void plan(const Pose2& pose, const std::vector<navigation::Circle>& obstacles);

  navigation::GlobalPlanner& planner_;
  NavigatorOptions options_;
  navigation::BlockageMonitor monitor_;
  // Replans, then fails, a navigation that stopped making progress.
  void watchStall(const Pose2& pose, TimeMs now, double remaining, NavigatorStep& out);
  // Fails a navigation held by an obstacle for give_up_blocked_after.
  void watchBlockage(TimeMs now, NavigatorStep& out);

  bool held_ = false;                    // stopped for an obstacle at the last update
  std::optional<TimeMs> blocked_since_;  // stopped for an obstacle without a break since
  double best_remaining_ = 0.0;          // least distance to go seen since the last progress
  TimeMs progress_at_ = 0;
  int stall_replans_ = 0;
  std::uint64_t goal_id_ = 0;
  Pose2 goal_;
  std::optional<navigation::PathFollower> follower_;
  NavFeedback state_;
  std::optional<TimeMs> last_update_;
  int replans_ = 0;
};

}  // namespace cobot::executive
