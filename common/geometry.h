// Planar geometry shared by the map, the planner, the localizer and the simulator:
// poses, wall segments, and the distance and intersection tests they all need.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <optional>

namespace cobot {

using Vec2 = Eigen::Vector2d;

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // radians

  Vec2 position() const { return {x, y}; }
  bool operator==(const Pose2&) const = default;
};

struct Segment {
  Vec2 a;
  Vec2 b;
  double length() const { return (b - a).norm(); }
};

// Wraps an angle into (-pi, pi].
double normalizeAngle(double angle);

// Composition and inverse of rigid 2-D transforms: compose(a, b) is b expressed in a's parent frame.
Pose2 compose(const Pose2& a, const Pose2& b);
Pose2 inverse(const Pose2& p);
// The motion from a to b in a's frame: compose(a, between(a, b)) == b.
Pose2 between(const Pose2& a, const Pose2& b);

double distancePointToSegment(const Vec2& p, const Segment& s);
// The closest point of s to p.
Vec2 closestPointOnSegment(const Vec2& p, const Segment& s);
bool segmentsIntersect(const Segment& s, const Segment& t);
double distanceSegmentToSegment(const Segment& s, const Segment& t);
// Distance along the ray origin + t*dir (dir unit) to segment s, if it hits.
std::optional<double> rayIntersect(const Vec2& origin, const Vec2& dir, const Segment& s);

}  // namespace cobot
