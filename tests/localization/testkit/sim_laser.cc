#include "tests/localization/testkit/sim_laser.h"

#include <cmath>
#include <limits>

namespace cobot::localization::testkit {
namespace {

std::optional<double> rayDisc(const Vec2& o, const Vec2& d, const Disc& disc) {
  const Vec2 w = o - disc.centre;
  const double b = w.dot(d), c = w.squaredNorm() - disc.radius * disc.radius;
  const double h = b * b - c;
  if (h < 0.0) return std::nullopt;
  const double t = -b - std::sqrt(h);
  if (t > 0.0) return t;
  return std::nullopt;
}

void addBox(std::vector<Segment>& w, double x0, double y0, double x1, double y1) {
  w.push_back({{x0, y0}, {x1, y0}});
  w.push_back({{x1, y0}, {x1, y1}});
  w.push_back({{x1, y1}, {x0, y1}});
  w.push_back({{x0, y1}, {x0, y0}});
}

// A row of rooms between x0 and the sum of `widths`, from the corridor wall at y_door to the
// back wall at y_back, each with a 1 m door at `door_at` (fraction of the room's width).
void addRooms(std::vector<Segment>& w, double x0, double y_door, double y_back, const std::vector<double>& widths,
              const std::vector<double>& door_at) {
  double x = x0;
  for (std::size_t i = 0; i < widths.size(); ++i) {
    const double door = x + 0.2 + door_at[i] * (widths[i] - 1.4);
    w.push_back({{x, y_door}, {door, y_door}});
    w.push_back({{door + 1.0, y_door}, {x + widths[i], y_door}});
    if (i > 0) w.push_back({{x, y_door}, {x, y_back}});
    x += widths[i];
  }
}

}  // namespace

ScanData simulateScan(const std::vector<Segment>& walls, const std::vector<Disc>& discs, const Pose2& robot,
                      const Pose2& sensor, const LaserModel& laser, TimeMs stamp, std::mt19937* rng) {
  const Pose2 origin = compose(robot, sensor);
  const Vec2 o = origin.position();
  std::vector<const Segment*> near;
  for (const auto& s : walls)
    if (distancePointToSegment(o, s) < laser.range_max) near.push_back(&s);
  std::normal_distribution<double> noise(0.0, laser.noise_sigma);
  ScanData scan;
  scan.stamp = stamp;
  scan.angle_min = laser.angle_min;
  scan.angle_increment = laser.angle_increment;
  scan.range_max = laser.range_max;
  scan.ranges.resize(laser.beams);
  for (int i = 0; i < laser.beams; ++i) {
    const double a = origin.theta + laser.angle_min + i * laser.angle_increment;
    const Vec2 d(std::cos(a), std::sin(a));
    double best = std::numeric_limits<double>::infinity();
    for (const Segment* s : near)
      if (auto t = rayIntersect(o, d, *s); t && *t < best) best = *t;
    for (const auto& disc : discs)
      if (auto t = rayDisc(o, d, disc); t && *t < best) best = *t;
    if (best < laser.range_max && rng && laser.noise_sigma > 0.0) best += noise(*rng);
    scan.ranges[i] = static_cast<float>(std::min(best, laser.range_max));
  }
  return scan;
}

Map oddRoom() {
  std::vector<Segment> w = {
      {{0, 0}, {12, 0}},   {{12, 0}, {12, 5}}, {{12, 5}, {13.5, 5}}, {{13.5, 5}, {13.5, 8}},
      {{13.5, 8}, {0, 8}}, {{0, 8}, {0, 0}},   {{4, 0}, {4, 3}},     {{8, 8}, {8, 6.5}},
  };
  addBox(w, 8.5, 2.0, 9.1, 2.6);
  return Map("odd room", std::move(w), {});
}

Map twinRooms() {
  std::vector<Segment> w = oddRoom().walls();
  const std::size_t n = w.size();
  for (std::size_t i = 0; i < n; ++i) w.push_back({w[i].a + Vec2(20, 0), w[i].b + Vec2(20, 0)});
  return Map("twin rooms", std::move(w), {});
}

Map officeFloor() {
  std::vector<Segment> w;
  addBox(w, 0, 0, 40, 22);
  addRooms(w, 0, 6, 0, {4, 5, 3.5, 6, 4, 4.5, 5, 8}, {0.2, 0.7, 0.5, 0.1, 0.9, 0.4, 0.6, 0.3});
  addRooms(w, 0, 16, 22, {6, 4, 4, 5, 3.5, 5.5, 4, 8}, {0.8, 0.3, 0.6, 0.5, 0.2, 0.9, 0.4, 0.7});
  // The central block has doors towards the south corridor only.
  w.push_back({{6, 13.5}, {34, 13.5}});
  w.push_back({{6, 8.5}, {6, 13.5}});
  w.push_back({{34, 8.5}, {34, 13.5}});
  addRooms(w, 6, 8.5, 13.5, {5, 4, 6, 3, 5, 5}, {0.5, 0.1, 0.8, 0.4, 0.3, 0.9});
  addBox(w, 2.3, 10.8, 2.7, 11.2);  // lobby pillars
  addBox(w, 38.3, 9.3, 38.7, 9.7);
  addBox(w, 38.3, 12.3, 38.7, 12.7);
  addBox(w, 15.0, 18.5, 16.2, 19.3);  // furniture in the rooms
  addBox(w, 27.0, 2.0, 27.8, 3.5);
  return Map("office floor", std::move(w), {});
}

}  // namespace cobot::localization::testkit
