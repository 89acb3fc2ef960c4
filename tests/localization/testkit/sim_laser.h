// A tiny simulated world for the localization tests and benchmarks: a brute-force laser
// ray-caster over walls and round obstacles (people, bins), and two synthetic floors. It uses
// only common/geometry, not the localizer's own grid, so that the two can disagree.
#pragma once

#include "common/geometry.h"
#include "common/map.h"
#include "common/time.h"
#include "robot/localization/scan.h"

#include <random>
#include <vector>

namespace cobot::localization::testkit {

struct Disc {
  Vec2 centre{0, 0};
  double radius = 0.25;
};

struct LaserModel {
  double angle_min = -2.35619449;       // -135 degrees
  double angle_increment = 0.01745329;  // 1 degree
  int beams = 271;
  double range_max = 20.0;
  double noise_sigma = 0.0;  // metres, Gaussian range noise
};

// The scan a laser at `sensor` (robot frame) sees from `robot`; beams with no hit read range_max.
ScanData simulateScan(const std::vector<Segment>& walls, const std::vector<Disc>& discs, const Pose2& robot,
                      const Pose2& sensor, const LaserModel& laser, TimeMs stamp, std::mt19937* rng = nullptr);

// A 12 x 8 m room with a wall stub, an alcove and a pillar: no symmetry, so one true pose.
Map oddRoom();

// Two copies of oddRoom(), the second 20 m east of the first: a scan cannot tell them apart,
// so a localizer told the wrong room stays there, and a whole-floor search cannot choose.
Map twinRooms();

// A 40 x 22 m office floor: two corridors joined by lobbies, rooms with open doors on both sides.
Map officeFloor();

}  // namespace cobot::localization::testkit
