// Small synthetic maps for the navigation tests, and independent (brute-force) checks.
#pragma once

#include "common/geometry.h"
#include "common/map.h"

#include <algorithm>
#include <limits>
#include <vector>

namespace cobot::navigation::testing {

inline std::vector<Segment> box(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}}, {{x1, y0}, {x1, y1}}, {{x1, y1}, {x0, y1}}, {{x0, y1}, {x0, y0}}};
}

inline void append(std::vector<Segment>& to, const std::vector<Segment>& more) {
  to.insert(to.end(), more.begin(), more.end());
}

// A corridor 24 m x 2 m (y in [0, 2]) with four 5 m x 4 m rooms above it, each with a 1 m door
// in its lower wall centred at x = 3, 9, 15, 21; the places are inside the rooms.
inline Map corridorWithRooms() {
  std::vector<Segment> walls = box(0, 0, 24, 6);
  walls.push_back({{0, 2}, {2.5, 2}});
  for (int i = 0; i < 4; ++i) {
    const double door = 3 + 6 * i;
    const double next = i < 3 ? door + 6 - 0.5 : 24;
    walls.push_back({{door + 0.5, 2}, {next, 2}});
    if (i < 3) walls.push_back({{door + 3, 2}, {door + 3, 6}});  // wall between rooms
  }
  std::vector<Place> places;
  for (int i = 0; i < 4; ++i) {
    Place p;
    p.id = "room" + std::to_string(i);
    p.pose = {3.0 + 6 * i, 4.5, 0.0};
    places.push_back(p);
  }
  Place hall;
  hall.id = "hall";
  hall.pose = {12, 1, 0};
  places.push_back(hall);
  return Map("corridor", walls, places);
}

// A U-shaped wall open to the left inside a 12 m x 10 m room: from inside the U the way to a
// point behind its base goes around an arm.
inline Map uShape() {
  std::vector<Segment> walls = box(0, 0, 12, 10);
  walls.push_back({{3, 2}, {8, 2}});
  walls.push_back({{8, 2}, {8, 8}});
  walls.push_back({{8, 8}, {3, 8}});
  return Map("u", walls, {});
}

// Smallest distance from the polyline to any wall, brute force.
inline double minClearance(const std::vector<Vec2>& path, const std::vector<Segment>& walls,
                           std::size_t skip_first_segments = 0) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1 + skip_first_segments; i < path.size(); ++i)
    for (const Segment& w : walls) best = std::min(best, distanceSegmentToSegment({path[i - 1], path[i]}, w));
  return best;
}

}  // namespace cobot::navigation::testing
