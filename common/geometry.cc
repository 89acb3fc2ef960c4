#include "common/geometry.h"

#include <algorithm>
#include <numbers>

namespace cobot {

double normalizeAngle(double angle) {
  angle = std::fmod(angle + std::numbers::pi, 2.0 * std::numbers::pi);
  if (angle <= 0.0) angle += 2.0 * std::numbers::pi;
  return angle - std::numbers::pi;
}

Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, normalizeAngle(a.theta + b.theta)};
}

Pose2 inverse(const Pose2& p) {
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  return {-c * p.x - s * p.y, s * p.x - c * p.y, normalizeAngle(-p.theta)};
}

Pose2 between(const Pose2& a, const Pose2& b) { return compose(inverse(a), b); }

Vec2 closestPointOnSegment(const Vec2& p, const Segment& s) {
  const Vec2 d = s.b - s.a;
  const double len2 = d.squaredNorm();
  if (len2 <= 0.0) return s.a;
  const double t = std::clamp((p - s.a).dot(d) / len2, 0.0, 1.0);
  return s.a + t * d;
}

double distancePointToSegment(const Vec2& p, const Segment& s) { return (p - closestPointOnSegment(p, s)).norm(); }

namespace {
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

int orientation(const Vec2& p, const Vec2& q, const Vec2& r) {
  const double v = cross(q - p, r - p);
  constexpr double kEps = 1e-12;
  return v > kEps ? 1 : (v < -kEps ? -1 : 0);
}

bool onSegment(const Vec2& p, const Vec2& q, const Vec2& r) {  // q on pr, given collinear
  return q.x() <= std::max(p.x(), r.x()) && q.x() >= std::min(p.x(), r.x()) && q.y() <= std::max(p.y(), r.y()) &&
         q.y() >= std::min(p.y(), r.y());
}
}  // namespace

bool segmentsIntersect(const Segment& s, const Segment& t) {
  const int o1 = orientation(s.a, s.b, t.a), o2 = orientation(s.a, s.b, t.b);
  const int o3 = orientation(t.a, t.b, s.a), o4 = orientation(t.a, t.b, s.b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && onSegment(s.a, t.a, s.b)) return true;
  if (o2 == 0 && onSegment(s.a, t.b, s.b)) return true;
  if (o3 == 0 && onSegment(t.a, s.a, t.b)) return true;
  if (o4 == 0 && onSegment(t.a, s.b, t.b)) return true;
  return false;
}

double distanceSegmentToSegment(const Segment& s, const Segment& t) {
  if (segmentsIntersect(s, t)) return 0.0;
  return std::min({distancePointToSegment(s.a, t), distancePointToSegment(s.b, t), distancePointToSegment(t.a, s),
                   distancePointToSegment(t.b, s)});
}

std::optional<double> rayIntersect(const Vec2& origin, const Vec2& dir, const Segment& s) {
  const Vec2 e = s.b - s.a;
  const double denom = cross(dir, e);
  if (std::abs(denom) < 1e-12) return std::nullopt;  // parallel
  const Vec2 w = s.a - origin;
  const double t = cross(w, e) / denom;
  const double u = cross(w, dir) / denom;
  if (t < 0.0 || u < 0.0 || u > 1.0) return std::nullopt;
  return t;
}

}  // namespace cobot
