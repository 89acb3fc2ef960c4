#include "robot/localization/scan.h"

#include <cmath>

namespace cobot::localization {

std::vector<Vec2> scanPoints(const ScanData& scan, const Pose2& sensor, std::size_t max_points) {
  std::vector<Vec2> out;
  out.reserve(scan.ranges.size());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    if (!std::isfinite(r) || r <= scan.range_min || r >= scan.range_max) continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const Pose2 hit = compose(sensor, Pose2{r * std::cos(a), r * std::sin(a), 0.0});
    out.emplace_back(hit.x, hit.y);
  }
  return thinned(out, max_points);
}

std::vector<Vec2> thinned(const std::vector<Vec2>& points, std::size_t max_points) {
  if (max_points == 0 || points.size() <= max_points) return points;
  std::vector<Vec2> out;
  out.reserve(max_points);
  const double stride = static_cast<double>(points.size()) / static_cast<double>(max_points);
  for (std::size_t k = 0; k < max_points; ++k)
    out.push_back(points[static_cast<std::size_t>(static_cast<double>(k) * stride)]);
  return out;
}

}  // namespace cobot::localization
