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

SegmentIndex::SegmentIndex(std::vector<Segment> segments, double cell_size) : grid_(std::move(segments), cell_size) {}

void SegmentIndex::near(const Vec2& p, double radius, std::vector<int>& out) const {
  out.clear();
  grid_.forWallsNear(p, radius, [&](std::uint32_t i) {
    out.push_back(static_cast<int>(i));
    return true;
  });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

std::optional<RayHit> SegmentIndex::raycast(const Vec2& origin, const Vec2& dir, double max_range) const {
  // A hit at the origin itself (a sensor on a wall's end) does not count.
  const auto hit = grid_.castRayHit(origin, dir, max_range, 1e-9);
  if (!hit) return std::nullopt;
  return RayHit{hit->range, static_cast<int>(hit->wall)};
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
