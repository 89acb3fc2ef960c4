#include "sim/world/laser.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cobot::sim {

void LaserConfig::validate() const {
  if (!(fov > 0.0 && fov <= 2.0 * std::numbers::pi)) throw std::invalid_argument("laser.fov must be in (0, 2 pi]");
  if (beams < 1) throw std::invalid_argument("laser.beams must be at least 1");
  if (!(range_min >= 0.0 && range_max > range_min))
    throw std::invalid_argument("laser.range_max must exceed range_min >= 0");
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) throw std::invalid_argument("laser.rate_hz must be in (0, 1000]");
  if (!(range_noise >= 0.0)) throw std::invalid_argument("laser.range_noise must be >= 0");
}

std::optional<double> rayCircle(const Vec2& origin, const Vec2& dir, const Circle& circle) {
  const Vec2 oc = circle.center - origin;
  const double c = oc.squaredNorm() - circle.radius * circle.radius;
  if (c <= 0.0) return std::nullopt;  // inside: a body the sensor sits in is not seen
  const double b = oc.dot(dir);
  if (b <= 0.0) return std::nullopt;
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  return b - std::sqrt(disc);
}

std::vector<double> castBeams(const WallGrid& walls, std::span<const Circle> bodies, const Pose2& sensor,
                              const LaserConfig& config) {
  const Vec2 origin = sensor.position();
  // Only bodies that can be within range matter; most of a large fleet is not.
  std::vector<Circle> near;
  for (const auto& b : bodies)
    if ((b.center - origin).norm() - b.radius <= config.range_max) near.push_back(b);

  std::vector<double> ranges(static_cast<std::size_t>(config.beams));
  const double a0 = sensor.theta + config.angleMin(), da = config.angleIncrement();
  for (int i = 0; i < config.beams; ++i) {
    const double a = a0 + i * da;
    const Vec2 dir(std::cos(a), std::sin(a));
    double best = walls.castRay(origin, dir, config.range_max).value_or(kNoReturn);
    for (const auto& c : near)
      if (auto t = rayCircle(origin, dir, c); t && *t < best) best = *t;
    ranges[static_cast<std::size_t>(i)] = best <= config.range_max ? best : kNoReturn;
  }
  return ranges;
}

LaserScan simulateScan(const WallGrid& walls, std::span<const Circle> bodies, const Pose2& sensor,
                       const LaserConfig& config, std::mt19937_64& rng) {
  LaserScan scan;
  scan.angle_min = static_cast<float>(config.angleMin());
  scan.angle_increment = static_cast<float>(config.angleIncrement());
  scan.range_min = static_cast<float>(config.range_min);
  scan.range_max = static_cast<float>(config.range_max);
  std::normal_distribution<double> noise(0.0, config.range_noise);
  const auto truth = castBeams(walls, bodies, sensor, config);
  scan.ranges.reserve(truth.size());
  for (double r : truth) {
    // One draw per beam, hit or not, so the noise stream does not depend on what was seen.
    const double e = config.range_noise > 0.0 ? noise(rng) : 0.0;
    if (r == kNoReturn) {
      scan.ranges.push_back(kNoReturn);
    } else {
      scan.ranges.push_back(static_cast<float>(std::clamp(r + e, config.range_min, config.range_max)));
    }
  }
  return scan;
}

}  // namespace cobot::sim
