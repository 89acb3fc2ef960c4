// Global path planner for a round, omnidirectional robot on the building map.
//
// Built once per map: an OMPL PRM* roadmap over the free space (milestones around every wall
// end, where shortest paths bend, plus uniform ones), every edge keeping the robot's clearance
// (radius + margin) from every wall, checked exactly against the wall segments. A query
// connects start and goal to the roadmap, searches it (A*), and smooths the result
// (string pulling, then OMPL's shortcutting), so it returns near-shortest paths in a few
// milliseconds and in bounded time. Extra round obstacles (a blockage seen by the laser) can be
// given per query; they do not change the roadmap. Not thread-safe: one query at a time.
#pragma once

#include "common/geometry.h"
#include "common/map.h"
#include "robot/navigation/clearance_map.h"

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace cobot::navigation {

struct PlannerOptions {
  double robot_radius = 0.25;  // m
  double margin = 0.1;         // m; plans keep robot_radius + margin from walls and obstacles
  // A start (the pose estimate) may be closer to a wall than the clearance, by up to this much
  // even closer than robot_radius (the estimate's error; a robot that was pushed): the plan
  // leaves keeping the clearance the start has. Closer still is StartInCollision.
  double start_tolerance = 0.1;  // m
  // Uniform milestones per square metre of the map's bounding box, on top of those around wall
  // ends.
  double milestones_per_m2 = 0.3;
  double corner_offset = 0.05;   // m beyond the clearance at which wall-end milestones sit
  double corner_spacing = 0.25;  // m; wall-end milestones closer than this to one are dropped
  int connect_neighbors = 16;    // roadmap milestones a start or goal is joined to, at most
  int shortcut_steps = 0;        // OMPL shortcutting attempts per plan (0: its default)

  double clearance() const { return robot_radius + margin; }
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

enum class PlanError {
  StartInCollision,  // start closer than robot_radius to a wall or obstacle, or off the map
  GoalInCollision,   // goal closer than the clearance to a wall or obstacle, or off the map
  Unreachable,       // no collision-free path keeps the clearance (on the roadmap)
};

struct PlanFailure {
  PlanError error;
  std::string reason;
};

struct Plan {
  std::vector<Vec2> points;  // polyline from the start position to the goal position
  double goal_heading = 0.0;
  double length = 0.0;  // m
};

using PlanResult = std::variant<Plan, PlanFailure>;

std::string_view toString(PlanError error);
double pathLength(const std::vector<Vec2>& points);

// Seeds OMPL's random numbers for the whole process, once, before any planner is built, so
// that roadmaps and smoothing repeat exactly (tests, benchmarks).
void seedPlanners(std::uint32_t seed);

class GlobalPlanner {
 public:
  explicit GlobalPlanner(const Map& map, PlannerOptions options = {});
  ~GlobalPlanner();
  GlobalPlanner(GlobalPlanner&&) noexcept;
  GlobalPlanner& operator=(GlobalPlanner&&) noexcept;

  PlanResult plan(const Pose2& start, const Pose2& goal, const std::vector<Circle>& obstacles = {});

  const PlannerOptions& options() const;
  const ClearanceMap& clearanceMap() const;
  std::size_t roadmapMilestones() const;
  std::size_t roadmapEdges() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::navigation
