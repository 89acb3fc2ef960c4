#include "common/wall_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace cobot {

WallGrid::WallGrid(std::vector<Segment> walls, double cell) : walls_(std::move(walls)), cell_(cell) {
  if (!(cell_ > 0.0)) throw std::invalid_argument("WallGrid: cell size must be positive");
  Vec2 lo(0, 0), hi(0, 0);
  if (!walls_.empty()) {
    lo = hi = walls_.front().a;
    for (const auto& w : walls_) {
      lo = lo.cwiseMin(w.a).cwiseMin(w.b);
      hi = hi.cwiseMax(w.a).cwiseMax(w.b);
    }
  }
  origin_ = lo;
  extent_max_ = hi;
  nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / cell_ + 1e-9)));
  ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / cell_ + 1e-9)));

  // Conservative rasterization: a wall is listed in every cell whose circumscribed circle it
  // touches. That may list a few extra cells, never miss one, which is what castRay relies on.
  const double half_diagonal = cell_ * std::sqrt(0.5) + 1e-9;
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx_) * ny_);
  for (std::uint32_t i = 0; i < walls_.size(); ++i) {
    const auto& w = walls_[i];
    const int x0 = cellX(std::min(w.a.x(), w.b.x())), x1 = cellX(std::max(w.a.x(), w.b.x()));
    const int y0 = cellY(std::min(w.a.y(), w.b.y())), y1 = cellY(std::max(w.a.y(), w.b.y()));
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        const Vec2 center = origin_ + Vec2((ix + 0.5) * cell_, (iy + 0.5) * cell_);
        if (distancePointToSegment(center, w) <= half_diagonal) cells[cellIndex(ix, iy)].push_back(i);
      }
  }
  offsets_.reserve(cells.size() + 1);
  offsets_.push_back(0);
  for (const auto& c : cells) {
    indices_.insert(indices_.end(), c.begin(), c.end());
    offsets_.push_back(static_cast<std::uint32_t>(indices_.size()));
  }
}

int WallGrid::cellX(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - origin_.x()) / cell_)), 0, nx_ - 1);
}

int WallGrid::cellY(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - origin_.y()) / cell_)), 0, ny_ - 1);
}

std::optional<WallGrid::Hit> WallGrid::castRayHit(const Vec2& origin, const Vec2& dir, double max_range,
                                                  double min_range) const {
  if (walls_.empty()) return std::nullopt;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Clip the ray to the grid's box (slab method), so a sensor outside the walls' extent works.
  const Vec2 lo = origin_, hi = origin_ + Vec2(nx_ * cell_, ny_ * cell_);
  double t_enter = 0.0, t_leave = max_range;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(dir[k]) < 1e-15) {
      if (origin[k] < lo[k] || origin[k] > hi[k]) return std::nullopt;
      continue;
    }
    double ta = (lo[k] - origin[k]) / dir[k], tb = (hi[k] - origin[k]) / dir[k];
    if (ta > tb) std::swap(ta, tb);
    t_enter = std::max(t_enter, ta);
    t_leave = std::min(t_leave, tb);
  }
  if (t_enter > t_leave) return std::nullopt;

  // Amanatides-Woo traversal from the entry point, nearest cell first.
  const Vec2 start = origin + t_enter * dir;
  int ix = cellX(start.x()), iy = cellY(start.y());
  const int step_x = dir.x() > 0 ? 1 : -1, step_y = dir.y() > 0 ? 1 : -1;
  const auto boundary = [&](int i, int step, int axis) { return origin_[axis] + (i + (step > 0 ? 1 : 0)) * cell_; };
  double t_max_x = std::abs(dir.x()) < 1e-15 ? kInf : (boundary(ix, step_x, 0) - origin.x()) / dir.x();
  double t_max_y = std::abs(dir.y()) < 1e-15 ? kInf : (boundary(iy, step_y, 1) - origin.y()) / dir.y();
  const double t_delta_x = std::abs(dir.x()) < 1e-15 ? kInf : cell_ / std::abs(dir.x());
  const double t_delta_y = std::abs(dir.y()) < 1e-15 ? kInf : cell_ / std::abs(dir.y());

  double best = kInf;
  std::size_t best_wall = 0;
  while (true) {
    const std::size_t k = cellIndex(ix, iy);
    for (std::uint32_t j = offsets_[k]; j < offsets_[k + 1]; ++j)
      if (auto t = rayIntersect(origin, dir, walls_[indices_[j]]); t && *t >= min_range && *t < best) {
        best = *t;
        best_wall = indices_[j];
      }
    const double t_exit = std::min(t_max_x, t_max_y);
    // A hit before this cell's exit cannot be beaten by a wall in a later cell.
    if (best <= t_exit || t_exit > t_leave) break;
    if (t_max_x < t_max_y) {
      ix += step_x;
      t_max_x += t_delta_x;
    } else {
      iy += step_y;
      t_max_y += t_delta_y;
    }
    if (ix < 0 || ix >= nx_ || iy < 0 || iy >= ny_) break;
  }
  if (best <= max_range) return Hit{best, best_wall};
  return std::nullopt;
}

double WallGrid::clearance(const Vec2& p, double limit) const {
  double best = limit;
  forWallsNear(p, limit, [&](std::uint32_t i) {
    best = std::min(best, distancePointToSegment(p, walls_[i]));
    return true;
  });
  return best;
}

std::optional<Vec2> WallGrid::nearestInSight(const Vec2& p, double reach,
                                             const std::function<bool(const Vec2&)>& accept) const {
  if (accept(p)) return p;
  constexpr int kDirections = 16;
  constexpr double kStep = 0.05;  // metres between rings
  for (double r = kStep; r <= reach + 1e-9; r += kStep)
    for (int k = 0; k < kDirections; ++k) {
      const double a = 2.0 * std::numbers::pi * k / kDirections;
      const Vec2 dir(std::cos(a), std::sin(a));
      const Vec2 q = p + r * dir;
      if (!castRay(p, dir, r) && accept(q)) return q;
    }
  return std::nullopt;
}

bool WallGrid::isMotionFree(const Vec2& a, const Vec2& b, double clearance) const {
  const Segment path{a, b};
  return forWallsAlong(a, b, clearance,
                       [&](std::uint32_t i) { return distanceSegmentToSegment(path, walls_[i]) >= clearance; });
}

}  // namespace cobot
