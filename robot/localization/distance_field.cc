#include "robot/localization/distance_field.h"

#include "robot/localization/segment_index.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cobot::localization {

DistanceField::DistanceField(const std::vector<Segment>& segments, double resolution, double max_distance)
    : res_(resolution), inv_res_(1.0 / resolution), max_(max_distance) {
  if (!(resolution > 0.0) || !(max_distance > 0.0))
    throw std::invalid_argument("DistanceField: resolution and max_distance must be > 0");
  if (segments.empty()) return;
  const auto [lo, hi] = boundsOf(segments);
  origin_ = lo - Vec2(max_, max_);
  nx_ = static_cast<int>(std::ceil((hi.x() + max_ - origin_.x()) / res_)) + 1;
  ny_ = static_cast<int>(std::ceil((hi.y() + max_ - origin_.y()) / res_)) + 1;
  cells_.assign(static_cast<std::size_t>(nx_) * ny_, static_cast<float>(max_));
  // Each segment only lowers the cells within max_distance of it, so the work is the area
  // swept around the walls rather than the whole floor times the wall count.
  for (const auto& s : segments) {
    const Vec2 a = s.a.cwiseMin(s.b) - Vec2(max_, max_), b = s.a.cwiseMax(s.b) + Vec2(max_, max_);
    const int x0 = std::max(0, static_cast<int>((a.x() - origin_.x()) * inv_res_));
    const int y0 = std::max(0, static_cast<int>((a.y() - origin_.y()) * inv_res_));
    const int x1 = std::min(nx_ - 1, static_cast<int>((b.x() - origin_.x()) * inv_res_));
    const int y1 = std::min(ny_ - 1, static_cast<int>((b.y() - origin_.y()) * inv_res_));
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        const Vec2 centre = origin_ + res_ * Vec2(ix + 0.5, iy + 0.5);
        float& c = cells_[static_cast<std::size_t>(iy) * nx_ + ix];
        c = std::min(c, static_cast<float>(distancePointToSegment(centre, s)));
      }
  }
}

}  // namespace cobot::localization
