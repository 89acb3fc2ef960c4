#include "robot/navigation/clearance_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cobot::nav {
namespace {
constexpr double kHalfDiagonal = 0.70710678118654752;  // of a unit cell
}

ClearanceMap::ClearanceMap(std::vector<Segment> walls, double cell)
    : walls_(std::move(walls)), cell_(cell) {
  if (!(cell > 0.0)) throw std::invalid_argument("ClearanceMap: cell size must be positive");
  Vec2 lo(0, 0), hi(0, 0);
  if (!walls_.empty()) {
    lo = hi = walls_.front().a;
    for (const auto& w : walls_) {
      lo = lo.cwiseMin(w.a).cwiseMin(w.b);
      hi = hi.cwiseMax(w.a).cwiseMax(w.b);
    }
  }
  origin_ = lo - Vec2(cell_, cell_);
  cols_ = static_cast<int>(std::ceil((hi.x() - origin_.x()) / cell_)) + 1;
  rows_ = static_cast<int>(std::ceil((hi.y() - origin_.y()) / cell_)) + 1;
  buckets_.resize(static_cast<std::size_t>(cols_) * rows_);
  for (std::uint32_t i = 0; i < walls_.size(); ++i) {
    const Segment& w = walls_[i];
    const auto c0 = ((w.a.cwiseMin(w.b) - origin_) / cell_).array().floor().cast<int>();
    const auto c1 = ((w.a.cwiseMax(w.b) - origin_) / cell_).array().floor().cast<int>();
    for (int r = c0.y(); r <= c1.y(); ++r)
      for (int c = c0.x(); c <= c1.x(); ++c) {
        const Vec2 centre = origin_ + cell_ * Vec2(c + 0.5, r + 0.5);
        // A long diagonal wall's box covers many cells it never touches.
        if (distancePointToSegment(centre, w) <= cell_ * kHalfDiagonal)
          buckets_[static_cast<std::size_t>(r) * cols_ + c].push_back(i);
      }
  }
}

template <typename F>
bool ClearanceMap::forWallsNear(const Vec2& a, const Vec2& b, double reach, F&& f) const {
  const auto c0 = ((a.cwiseMin(b).array() - reach - origin_.array()) / cell_).floor().cast<int>();
  const auto c1 = ((a.cwiseMax(b).array() + reach - origin_.array()) / cell_).floor().cast<int>();
  const Segment path{a, b};
  const bool is_point = a == b;
  for (int r = std::max(0, c0.y()); r <= std::min(rows_ - 1, c1.y()); ++r)
    for (int c = std::max(0, c0.x()); c <= std::min(cols_ - 1, c1.x()); ++c) {
      if (!is_point) {
        const Vec2 centre = origin_ + cell_ * Vec2(c + 0.5, r + 0.5);
        if (distancePointToSegment(centre, path) > reach + cell_ * kHalfDiagonal) continue;
      }
      for (std::uint32_t i : buckets_[static_cast<std::size_t>(r) * cols_ + c])
        if (!f(walls_[i])) return false;
    }
  return true;
}

double ClearanceMap::distance(const Vec2& p, double reach) const {
  double best = reach;
  for (const auto& o : obstacles_) best = std::min(best, (p - o.center).norm() - o.radius);
  forWallsNear(p, p, reach, [&](const Segment& w) {
    best = std::min(best, distancePointToSegment(p, w));
    return true;
  });
  return std::max(best, 0.0);
}

bool ClearanceMap::isMotionFreeOfObstacles(const Vec2& a, const Vec2& b, double clearance) const {
  const Segment path{a, b};
  return std::all_of(obstacles_.begin(), obstacles_.end(), [&](const Circle& o) {
    return distancePointToSegment(o.center, path) >= clearance + o.radius;
  });
}

bool ClearanceMap::isMotionFree(const Vec2& a, const Vec2& b, double clearance) const {
  if (!isMotionFreeOfObstacles(a, b, clearance)) return false;
  const Segment path{a, b};
  return forWallsNear(a, b, clearance, [&](const Segment& w) {
    return distanceSegmentToSegment(path, w) >= clearance;
  });
}

}  // namespace cobot::nav
