// The localizer's questions about a map's segments — which lie near a point, which one a ray
// from the sensor hits first, whether a point is visible — answered over the shared WallGrid.
#pragma once

#include "common/geometry.h"
#include "common/map.h"
#include "common/wall_grid.h"

#include <optional>
#include <vector>

namespace cobot::localization {

// The bounding box of the segments (all zero for none).
MapBounds boundsOf(const std::vector<Segment>& segments);

struct RayHit {
  double range = 0.0;
  int segment = -1;  // index into SegmentIndex::segments()
};

class SegmentIndex {
 public:
  // cell_size > 0 (metres); an empty segment list gives an index that finds nothing.
  SegmentIndex(std::vector<Segment> segments, double cell_size);

  const std::vector<Segment>& segments() const { return grid_.walls(); }

  // Indices of the segments that may lie within `radius` of p: a sorted superset that the
  // caller measures exactly.
  void near(const Vec2& p, double radius, std::vector<int>& out) const;

  // The first segment hit by origin + t * dir with 0 < t <= max_range (dir a unit vector).
  std::optional<RayHit> raycast(const Vec2& origin, const Vec2& dir, double max_range) const;

  // True when no segment other than `except` crosses the straight line from `from` to `to`
  // (a centimetre short of `to`, so that walls meeting there do not hide it).
  bool visible(const Vec2& from, const Vec2& to, int except) const;

 private:
  WallGrid grid_;
};

}  // namespace cobot::localization
