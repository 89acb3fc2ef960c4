// Clearance queries against the building's walls and a few extra round obstacles, for the
// planner (is this point / straight motion at least `clearance` from everything?) and for
// anyone who needs the distance to the nearest wall. The walls are a cobot::WallGrid, so a
// query looks only at the walls near it; answers are exact (segment geometry, no rasterizing).
#pragma once

#include "common/geometry.h"
#include "common/map.h"
#include "common/wall_grid.h"

#include <vector>

namespace cobot::navigation {

// A round obstacle that is not in the map (a person, a cart seen by the laser), world frame.
struct Circle {
  Vec2 center;
  double radius = 0.0;
};

class ClearanceMap {
 public:
  // `cell` is the grid's cell size in metres; a query of reach r looks at the cells within r.
  explicit ClearanceMap(std::vector<Segment> walls, double cell = 1.0);
  explicit ClearanceMap(const Map& map, double cell = 1.0) : ClearanceMap(map.walls(), cell) {}

  // Replaces the extra obstacles (empty by default); they count like walls in every query.
  void setObstacles(std::vector<Circle> obstacles) { obstacles_ = std::move(obstacles); }
  const std::vector<Circle>& obstacles() const { return obstacles_; }

  // Distance from p to the nearest wall or obstacle, capped at `reach` (returns `reach` when
  // nothing is closer).
  double distance(const Vec2& p, double reach) const;
  // True when every point of the straight motion a -> b is at least `clearance` from every
  // wall and obstacle.
  bool isFree(const Vec2& p, double clearance) const { return distance(p, clearance) >= clearance; }
  bool isMotionFree(const Vec2& a, const Vec2& b, double clearance) const;
  // The same, against the extra obstacles only (walls are assumed already checked).
  bool isMotionFreeOfObstacles(const Vec2& a, const Vec2& b, double clearance) const;

  const std::vector<Segment>& walls() const { return grid_.walls(); }
  const WallGrid& wallGrid() const { return grid_; }
  // The walls' bounding box grown by one cell at the low sides, one to two at the high ones.
  MapBounds bounds() const { return bounds_; }

 private:
  WallGrid grid_;
  MapBounds bounds_;
  std::vector<Circle> obstacles_;
};

}  // namespace cobot::navigation
