#include "robot/localization/segment_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cobot::localization {

MapBounds boundsOf(const std::vector<Segment>& segments) {
  if (segments.empty()) return {};
  MapBounds b{segments.front().a, segments.front().a};
  for (const auto& s : segments) {
    b.min = b.min.cwiseMin(s.a).cwiseMin(s.b);
    b.max = b.max.cwiseMax(s.a).cwiseMax(s.b);
  }
  return b;
}

SegmentIndex::SegmentIndex(std::vector<Segment> segments, double cell_size)
    : segments_(std::move(segments)), cell_(cell_size) {
  if (!(cell_size > 0.0)) throw std::invalid_argument("SegmentIndex: cell_size must be > 0");
  if (segments_.empty()) return;
  const auto [lo, hi] = boundsOf(segments_);
  origin_ = lo - Vec2(cell_, cell_);
  nx_ = static_cast<int>(std::ceil((hi.x() - origin_.x()) / cell_)) + 1;
  ny_ = static_cast<int>(std::ceil((hi.y() - origin_.y()) / cell_)) + 1;
  cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  // A segment touching a square cell passes within half its diagonal of the centre.
  const double reach = cell_ * std::sqrt(0.5) + 1e-9;
  for (int i = 0; i < static_cast<int>(segments_.size()); ++i) {
    const Segment& s = segments_[i];
    const Vec2 a = s.a.cwiseMin(s.b), b = s.a.cwiseMax(s.b);
    const int x0 = static_cast<int>((a.x() - origin_.x()) / cell_);
    const int x1 = static_cast<int>((b.x() - origin_.x()) / cell_);
    const int y0 = static_cast<int>((a.y() - origin_.y()) / cell_);
    const int y1 = static_cast<int>((b.y() - origin_.y()) / cell_);
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        const Vec2 centre = origin_ + cell_ * Vec2(ix + 0.5, iy + 0.5);
        if (distancePointToSegment(centre, s) <= reach) cells_[iy * nx_ + ix].push_back(i);
      }
  }
}

bool SegmentIndex::cellOf(const Vec2& p, int& ix, int& iy) const {
  ix = static_cast<int>(std::floor((p.x() - origin_.x()) / cell_));
  iy = static_cast<int>(std::floor((p.y() - origin_.y()) / cell_));
  return ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_;
}

void SegmentIndex::near(const Vec2& p, double radius, std::vector<int>& out) const {
  out.clear();
  if (cells_.empty()) return;
  const int x0 = std::max(0, static_cast<int>(std::floor((p.x() - radius - origin_.x()) / cell_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((p.y() - radius - origin_.y()) / cell_)));
  const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((p.x() + radius - origin_.x()) / cell_)));
  const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((p.y() + radius - origin_.y()) / cell_)));
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const auto& c = cell(ix, iy);
      out.insert(out.end(), c.begin(), c.end());
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

std::optional<RayHit> SegmentIndex::raycast(const Vec2& origin, const Vec2& dir,
                                            double max_range) const {
  if (cells_.empty()) return std::nullopt;
  // Clip the ray to the grid's box (slab method) so that rays from outside still walk it.
  const Vec2 lo = origin_, hi = origin_ + cell_ * Vec2(nx_, ny_);
  double t_in = 0.0, t_out = max_range;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(dir[k]) < 1e-15) {
      if (origin[k] < lo[k] || origin[k] >= hi[k]) return std::nullopt;
      continue;
    }
    double t0 = (lo[k] - origin[k]) / dir[k], t1 = (hi[k] - origin[k]) / dir[k];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
  if (t_in > t_out) return std::nullopt;

  // Amanatides-Woo walk over the cells the ray crosses.
  const Vec2 start = origin + (t_in + 1e-9) * dir;
  int ix = 0, iy = 0;
  cellOf(start, ix, iy);
  ix = std::clamp(ix, 0, nx_ - 1);
  iy = std::clamp(iy, 0, ny_ - 1);
  const int step_x = dir.x() > 0 ? 1 : -1, step_y = dir.y() > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  auto boundary = [&](int i, int step, int k) {
    if (std::abs(dir[k]) < 1e-15) return kInf;
    const double edge = origin_[k] + cell_ * (i + (step > 0 ? 1 : 0));
    return (edge - origin[k]) / dir[k];
  };
  double next_x = boundary(ix, step_x, 0), next_y = boundary(iy, step_y, 1);
  const double dt_x = std::abs(dir.x()) < 1e-15 ? kInf : cell_ / std::abs(dir.x());
  const double dt_y = std::abs(dir.y()) < 1e-15 ? kInf : cell_ / std::abs(dir.y());

  RayHit best{kInf, -1};
  while (true) {
    for (int i : cell(ix, iy)) {
      const auto t = rayIntersect(origin, dir, segments_[i]);
      if (t && *t > 1e-9 && *t <= max_range && *t < best.range) best = {*t, i};
    }
    const double cell_exit = std::min(next_x, next_y);
    if (best.segment >= 0 && best.range <= cell_exit) break;
    if (cell_exit > t_out) break;
    if (next_x < next_y) {
      ix += step_x;
      next_x += dt_x;
    } else {
      iy += step_y;
      next_y += dt_y;
    }
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) break;
  }
  if (best.segment < 0) return std::nullopt;
  return best;
}

bool SegmentIndex::visible(const Vec2& from, const Vec2& to, int except) const {
  // A ray crosses a segment at most once, so a hit on `except` before `to` means nothing else
  // came first; the slack lets corners where walls meet at `to` count as visible.
  constexpr double kSlack = 0.01;
  const Vec2 d = to - from;
  const double length = d.norm();
  if (length <= kSlack) return true;
  const auto hit = raycast(from, d / length, length - kSlack);
  return !hit || hit->segment == except;
}

}  // namespace cobot::localization
