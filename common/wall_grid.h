// A uniform grid over a map's wall segments, so that a query looks only at the walls near it
// instead of at every wall of a building-sized map. One index serves the simulator's laser
// (castRay), the planner's and the travel oracle's clearance tests (clearance, isMotionFree)
// and anyone who wants the walls near a point or a segment (forWallsNear, forWallsAlong).
// The grid only picks candidates: every answer is exact segment geometry, never rasterized.
// Immutable after construction; const member functions may be called concurrently.
#pragma once

#include "common/geometry.h"
#include "common/map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace cobot {

class WallGrid {
 public:
  // `cell` is the side of a grid cell in metres; about a metre suits office corridors.
  // Throws std::invalid_argument unless cell > 0.
  explicit WallGrid(std::vector<Segment> walls, double cell = 1.0);

  // Calls f(i), i an index into walls(), for the walls listed in the cells within `reach` of p
  // (a square of side 2 * reach): every wall within `reach` of p comes, and maybe some farther
  // ones, so f does the exact test. A wall listed in several of those cells comes once per cell
  // (finding it once only would cost a mark per wall and query); f's answer must not depend on
  // that. f returns false to stop early; the call returns false when f stopped it.
  template <class F>
  bool forWallsNear(const Vec2& p, double reach, F&& f) const;
  // The same for the walls within `reach` of the segment a -> b, taking the cells from a's end,
  // so that a search for a blocking wall near a stops early.
  template <class F>
  bool forWallsAlong(const Vec2& a, const Vec2& b, double reach, F&& f) const;

  struct Hit {
    double range = 0.0;
    std::size_t wall = 0;  // index into walls()
  };
  // The first wall hit along origin + t*dir (dir a unit vector) with min_range <= t <= max_range.
  std::optional<Hit> castRayHit(const Vec2& origin, const Vec2& dir, double max_range, double min_range = 0.0) const;
  // Its distance only.
  std::optional<double> castRay(const Vec2& origin, const Vec2& dir, double max_range) const {
    const auto hit = castRayHit(origin, dir, max_range);
    return hit ? std::optional<double>(hit->range) : std::nullopt;
  }
  // Distance from p to the nearest wall, or `limit` when no wall is closer than `limit`.
  double clearance(const Vec2& p, double limit) const;
  // True when every point of the straight motion a -> b is at least `clearance` from every wall.
  bool isMotionFree(const Vec2& a, const Vec2& b, double clearance) const;
  // The nearest point to p, within `reach`, where `accept` holds and that p sees (no wall between
  // them): p itself when accepted, else the first accepted point on rings 5 cm apart, 16
  // directions each; nullopt when none is. For a body standing a little too close to a wall.
  std::optional<Vec2> nearestInSight(const Vec2& p, double reach, const std::function<bool(const Vec2&)>& accept) const;

  const std::vector<Segment>& walls() const { return walls_; }
  double cellSize() const { return cell_; }
  // The walls' bounding box (all zero without walls).
  MapBounds extent() const { return {origin_, extent_max_}; }

 private:
  // The cell holding a coordinate, clamped into the grid.
  int cellX(double x) const;
  int cellY(double y) const;
  // The cells of the grid that meet [lo, hi] along an axis (0: x, 1: y); false when none do.
  bool cellSpan(int axis, double lo, double hi, int& first, int& last) const;
  std::size_t cellIndex(int ix, int iy) const { return static_cast<std::size_t>(iy) * nx_ + ix; }
  // Calls f(i) for the walls listed in cell (ix, iy); false when f stopped.
  template <class F>
  bool visitCell(int ix, int iy, F& f) const;

  std::vector<Segment> walls_;
  double cell_;
  Vec2 origin_{0, 0};  // lower corner of cell (0, 0): the walls' lower corner
  Vec2 extent_max_{0, 0};
  int nx_ = 1;
  int ny_ = 1;
  // Walls listed in cell k: indices_[offsets_[k] .. offsets_[k+1]).
  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> indices_;
};

inline bool WallGrid::cellSpan(int axis, double lo, double hi, int& first, int& last) const {
  const int n = axis == 0 ? nx_ : ny_;
  // In doubles first: a far query must not overflow the int.
  const double f = std::floor((lo - origin_[axis]) / cell_), l = std::floor((hi - origin_[axis]) / cell_);
  if (!(f <= l) || l < 0 || f >= n) return false;
  first = static_cast<int>(std::max(f, 0.0));
  last = static_cast<int>(std::min(l, n - 1.0));
  return true;
}

template <class F>
bool WallGrid::visitCell(int ix, int iy, F& f) const {
  const std::size_t k = cellIndex(ix, iy);
  for (std::uint32_t j = offsets_[k]; j < offsets_[k + 1]; ++j)
    if (!f(indices_[j])) return false;
  return true;
}

template <class F>
bool WallGrid::forWallsNear(const Vec2& p, double reach, F&& f) const {
  int x0, x1, y0, y1;
  if (!cellSpan(0, p.x() - reach, p.x() + reach, x0, x1) || !cellSpan(1, p.y() - reach, p.y() + reach, y0, y1))
    return true;
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix)
      if (!visitCell(ix, iy, f)) return false;
  return true;
}

template <class F>
bool WallGrid::forWallsAlong(const Vec2& a, const Vec2& b, double reach, F&& f) const {
  // Slice by slice, the cells that meet the segment grown by `reach` into a square-ended band:
  // the part of a -> b within `reach` of the slice, widened by `reach` on both sides. Slices are
  // rows when the segment runs more along x, columns otherwise, so they are few and each is a
  // long run of cells (fewer divisions per cell); slices and cells go from a's end.
  const Vec2 d = b - a;
  const int slice_axis = std::abs(d.x()) >= std::abs(d.y()) ? 1 : 0, run_axis = 1 - slice_axis;
  int s0, s1;
  if (!cellSpan(slice_axis, std::min(a[slice_axis], b[slice_axis]) - reach,
                std::max(a[slice_axis], b[slice_axis]) + reach, s0, s1))
    return true;
  if (d[slice_axis] < 0) std::swap(s0, s1);
  for (int s = s0;; s += d[slice_axis] < 0 ? -1 : 1) {
    double t0 = 0.0, t1 = 1.0;
    if (d[slice_axis] != 0.0) {
      const double lo = origin_[slice_axis] + s * cell_ - reach, hi = lo + cell_ + 2 * reach;
      const double ta = (lo - a[slice_axis]) / d[slice_axis], tb = (hi - a[slice_axis]) / d[slice_axis];
      t0 = std::max(0.0, std::min(ta, tb));
      t1 = std::min(1.0, std::max(ta, tb));
    }
    const double ua = a[run_axis] + t0 * d[run_axis], ub = a[run_axis] + t1 * d[run_axis];
    int c0, c1;
    if (t0 <= t1 && cellSpan(run_axis, std::min(ua, ub) - reach, std::max(ua, ub) + reach, c0, c1)) {
      if (d[run_axis] < 0) std::swap(c0, c1);
      for (int c = c0;; c += d[run_axis] < 0 ? -1 : 1) {
        if (!(slice_axis == 0 ? visitCell(s, c, f) : visitCell(c, s, f))) return false;
        if (c == c1) break;
      }
    }
    if (s == s1) break;
  }
  return true;
}

}  // namespace cobot
