// A uniform grid over the map's wall segments, so that ray casts and clearance queries look
// only at the walls near the ray or the point instead of every wall of a building-sized map.
#pragma once

#include "common/geometry.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace cobot::sim {

class WallGrid {
 public:
  // `cell` is the side of a grid cell in metres; about a metre suits office corridors.
  explicit WallGrid(std::vector<Segment> walls, double cell = 1.0);

  // Distance along origin + t*dir (dir a unit vector) to the first wall with t <= max_range.
  std::optional<double> castRay(const Vec2& origin, const Vec2& dir, double max_range) const;
  // Distance from p to the nearest wall, or `limit` when no wall is closer than `limit`.
  double clearance(const Vec2& p, double limit) const;

  const std::vector<Segment>& walls() const { return walls_; }
  double cellSize() const { return cell_; }

 private:
  int cellX(double x) const;
  int cellY(double y) const;
  // Walls listed in cell (ix, iy): indices_[offsets_[k] .. offsets_[k+1]).
  std::size_t cellIndex(int ix, int iy) const { return static_cast<std::size_t>(iy) * nx_ + ix; }

  std::vector<Segment> walls_;
  double cell_;
  Vec2 origin_{0, 0};
  int nx_ = 1;
  int ny_ = 1;
  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> indices_;
};

}  // namespace cobot::sim
