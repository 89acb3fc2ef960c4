// The simulated planar laser: beams ray-cast from the sensor against the walls (through a
// WallGrid) and against round bodies (people, other robots), with Gaussian range noise.
#pragma once

#include "common/geometry.h"
#include "common/time.h"
#include "common/wall_grid.h"

#include <limits>
#include <numbers>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace cobot::sim {

struct LaserConfig {
  double fov = 240.0 * std::numbers::pi / 180.0;  // radians, centred on the robot's heading
  int beams = 361;
  double range_min = 0.02;  // metres
  double range_max = 8.0;
  double rate_hz = 10.0;
  double range_noise = 0.01;  // standard deviation of the range error, metres

  // Throws std::invalid_argument naming the bad field.
  void validate() const;
  double angleMin() const { return -fov / 2.0; }
  double angleIncrement() const { return beams > 1 ? fov / (beams - 1) : 0.0; }
};

// A range for a beam that hit nothing within range_max (greater than range_max, as on the wire).
inline constexpr float kNoReturn = std::numeric_limits<float>::infinity();

struct Circle {
  Vec2 center;
  double radius = 0.0;
};

struct LaserScan {
  std::string robot_id;
  TimeMs stamp = 0;
  float angle_min = 0;  // radians, robot frame
  float angle_increment = 0;
  float range_min = 0;
  float range_max = 0;
  std::vector<float> ranges;  // kNoReturn where nothing was hit
  bool operator==(const LaserScan&) const = default;
};

// Distance along origin + t*dir (unit dir) to the circle's boundary, if the ray hits it and the
// origin is outside the circle.
std::optional<double> rayCircle(const Vec2& origin, const Vec2& dir, const Circle& circle);

// True ranges (no noise) of every beam from `sensor`; kNoReturn beyond range_max.
std::vector<double> castBeams(const WallGrid& walls, std::span<const Circle> bodies, const Pose2& sensor,
                              const LaserConfig& config);

// One scan with noise drawn from `rng`; noisy ranges are kept within [range_min, range_max].
LaserScan simulateScan(const WallGrid& walls, std::span<const Circle> bodies, const Pose2& sensor,
                       const LaserConfig& config, std::mt19937_64& rng);

}  // namespace cobot::sim
