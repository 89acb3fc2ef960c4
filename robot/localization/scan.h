// A planar laser scan as the robot's driver delivers it, and its conversion to points.
#pragma once

#include "common/geometry.h"
#include "common/time.h"

#include <cstddef>
#include <vector>

namespace cobot::localization {

struct ScanData {
  TimeMs stamp = 0;              // when the scan was taken
  double angle_min = 0.0;        // radians, of the first beam in the laser frame
  double angle_increment = 0.0;  // radians between beams
  std::vector<float> ranges;     // metres; <= range_min, >= range_max or not finite: no return
  double range_min = 0.02;
  double range_max = 30.0;
};

// The returns of `scan` as points in the robot frame (the laser sits at `sensor` in it), in beam
// order, thinned to `max_points` (0 keeps every return).
std::vector<Vec2> scanPoints(const ScanData& scan, const Pose2& sensor, std::size_t max_points = 0);

// At most `max_points` of `points` (0: all), spread evenly over them, order kept.
std::vector<Vec2> thinned(const std::vector<Vec2>& points, std::size_t max_points);

}  // namespace cobot::localization
