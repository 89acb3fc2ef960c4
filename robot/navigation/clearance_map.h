// Clearance queries against the building's walls and a few extra round obstacles, for the
// planner (is this point / straight motion at least `clearance` from everything?) and for
// anyone who needs the distance to the nearest wall. Walls are bucketed in a uniform grid, so
// a query looks only at the walls near it; answers are exact (segment geometry, no rasterizing).
#pragma once

#include "common/geometry.h"
#include "common/map.h"

#include <cstdint>
#include <vector>

namespace cobot::nav {

// A round obstacle that is not in the map (a person, a cart seen by the laser), world frame.
struct Circle {
  Vec2 center;
  double radius = 0.0;
};

class ClearanceMap {
 public:
  // `cell` is the bucket size in metres; a query of reach r looks at the cells within r.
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

  const std::vector<Segment>& walls() const { return walls_; }
  MapBounds bounds() const { return {origin_, origin_ + cell_ * Vec2(cols_, rows_)}; }

 private:
  // Calls f(wall) for the walls bucketed in cells within `reach` of the segment a -> b (a wall
  // may come more than once); f returns false to stop early. Returns false if stopped.
  template <typename F>
  bool forWallsNear(const Vec2& a, const Vec2& b, double reach, F&& f) const;

  std::vector<Segment> walls_;
  std::vector<Circle> obstacles_;
  double cell_;
  Vec2 origin_;
  int cols_ = 0;
  int rows_ = 0;
  std::vector<std::vector<std::uint32_t>> buckets_;  // row-major, wall indices
};

}  // namespace cobot::nav
