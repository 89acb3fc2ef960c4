#include "robot/navigation/clearance_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cobot::navigation {

ClearanceMap::ClearanceMap(std::vector<Segment> walls, double cell) : grid_(std::move(walls), cell) {
  // The planner samples inside bounds(), so they keep a margin around the walls: the same box
  // as before the grid was shared, whole cells from one cell below the walls' lower corner.
  const MapBounds box = grid_.extent();
  const Vec2 origin = box.min - Vec2(cell, cell);
  const double cols = std::ceil((box.max.x() - origin.x()) / cell) + 1;
  const double rows = std::ceil((box.max.y() - origin.y()) / cell) + 1;
  bounds_ = {origin, origin + cell * Vec2(cols, rows)};
}

double ClearanceMap::distance(const Vec2& p, double reach) const {
  double best = grid_.clearance(p, reach);
  for (const auto& o : obstacles_) best = std::min(best, (p - o.center).norm() - o.radius);
  return std::max(best, 0.0);
}

bool ClearanceMap::isMotionFreeOfObstacles(const Vec2& a, const Vec2& b, double clearance) const {
  const Segment path{a, b};
  return std::all_of(obstacles_.begin(), obstacles_.end(),
                     [&](const Circle& o) { return distancePointToSegment(o.center, path) >= clearance + o.radius; });
}

bool ClearanceMap::isMotionFree(const Vec2& a, const Vec2& b, double clearance) const {
  return isMotionFreeOfObstacles(a, b, clearance) && grid_.isMotionFree(a, b, clearance);
}

}  // namespace cobot::navigation
