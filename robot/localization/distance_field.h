// The distance from every cell of a fine grid to the nearest wall, clamped: the fast likelihood
// that the correlative pose search scores candidate poses with.
#pragma once

#include "common/geometry.h"

#include <vector>

namespace cobot::localization {

class DistanceField {
 public:
  // Covers the segments' bounding box plus max_distance; resolution and max_distance > 0.
  DistanceField(const std::vector<Segment>& segments, double resolution, double max_distance);

  // Distance to the nearest wall at the cell holding p, at most maxDistance() (also outside).
  double at(const Vec2& p) const {
    const int ix = static_cast<int>((p.x() - origin_.x()) * inv_res_);
    const int iy = static_cast<int>((p.y() - origin_.y()) * inv_res_);
    if (p.x() < origin_.x() || p.y() < origin_.y() || ix >= nx_ || iy >= ny_) return max_;
    return cells_[static_cast<std::size_t>(iy) * nx_ + ix];
  }
  double maxDistance() const { return max_; }
  double resolution() const { return res_; }
  Vec2 min() const { return origin_; }
  Vec2 max() const { return origin_ + res_ * Vec2(nx_, ny_); }

 private:
  double res_;
  double inv_res_;
  double max_;
  Vec2 origin_{0, 0};
  int nx_ = 0;
  int ny_ = 0;
  std::vector<float> cells_;
};

}  // namespace cobot::localization
