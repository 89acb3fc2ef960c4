// Obstacle stop: is anything the laser sees within stopping distance in the corridor the
// robot is about to sweep (its width, in the direction of the commanded motion)? The caller
// stops and waits while it is; a blockage that stays for a configurable time is handed to the
// planner as round obstacles for a replan around it. Returns the map explains (a wall, where the
// pose estimate puts it) are not obstacles. Pure: scans, commands and `now` come in.
#pragma once

#include "common/geometry.h"
#include "common/time.h"
#include "common/wall_grid.h"
#include "robot/navigation/clearance_map.h"
#include "robot/navigation/path_follower.h"

#include <optional>
#include <vector>

namespace cobot::navigation {

// One planar laser sweep in the robot's frame (beam i at angle_min + i * angle_increment).
// A range outside [range_min, range_max] or not finite is no return.
struct LaserScan {
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;
  std::vector<float> ranges;
};

struct ObstacleStopOptions {
  double robot_radius = 0.25;           // m
  double side_margin = 0.05;            // m: the corridor is 2 * (robot_radius + side_margin) wide
  double min_stop_distance = 0.3;       // m kept free ahead of the robot's front even at low speed
  double reaction_time = 0.2;           // s travelled at the commanded speed before braking
  double max_decel = 0.5;               // m/s^2 braking
  TimeMs replan_after = 5 * kSecondMs;  // a blockage lasting this long is planned around
  double obstacle_radius = 0.15;        // m: each blocking laser point becomes a circle this big
  double blockage_range = 2.0;          // m ahead of the front: points up to here count as the blockage
  // Once stopped, the robot goes on only when the way is this clear ahead of its front: the
  // stopping distance at a standstill is short, and without this margin a robot that braked
  // for a person would creep up to them and past them.
  double resume_distance = 1.0;  // m
  // A return this close to a mapped wall is that wall: it covers the range noise and the pose
  // estimate's error, and is well below a person's reach from a wall they stand at.
  double map_tolerance = 0.15;  // m

  // Free distance needed ahead of the front when moving at `speed` (m/s).
  double stopDistance(double speed) const;
  void validate() const;  // throws std::invalid_argument naming the bad field
};

struct AheadCheck {
  bool blocked = false;
  std::optional<double> gap;  // m from the robot's front to the nearest point in the corridor
};

// Laser returns as points in the robot's frame.
std::vector<Vec2> scanPoints(const LaserScan& scan);

// The map, for telling walls from obstacles. The planner already keeps the robot's clearance
// from walls; stopping for them would hold the robot at every door jamb it turns past (and a
// replan around a jamb's points finds no way through the door).
struct KnownWalls {
  const WallGrid& walls;
  Pose2 pose;  // the robot's pose estimate on the map
};

// Checks the corridor in the direction of `motion`'s translation (a rotation in place sweeps
// nothing). Pass the motion the robot wants to make, also while it is stopped and waiting.
// With `known`, returns within options.map_tolerance of a mapped wall are not obstacles.
AheadCheck checkAhead(const LaserScan& scan, const Twist& motion, const ObstacleStopOptions& options,
                      const KnownWalls* known = nullptr);

// The laser points that block `motion` (in the corridor, up to blockage_range ahead of the
// front), in the world frame of `pose`, as circles for the planner; with `walls`, not those
// the map explains.
std::vector<Circle> blockageObstacles(const LaserScan& scan, const Twist& motion, const Pose2& pose,
                                      const ObstacleStopOptions& options, const WallGrid* walls = nullptr);

enum class StopAction {
  Go,      // clear: follow the path
  Wait,    // blocked: hold still
  Replan,  // blocked for replan_after: plan around blockageObstacles(), then go on
};

// Turns the per-scan checks into the stop / wait / replan decision over time.
class BlockageMonitor {
 public:
  explicit BlockageMonitor(TimeMs replan_after) : replan_after_(replan_after) {}
  StopAction update(TimeMs now, bool blocked);
  void reset() { blocked_since_.reset(); }

 private:
  TimeMs replan_after_;
  std::optional<TimeMs> blocked_since_;
};

}  // namespace cobot::navigation
