#include "robot/navigation/obstacle_stop.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cobot::navigation {
namespace {

constexpr double kStill = 1e-3;  // m/s below which the base is not translating

struct Corridor {
  Vec2 direction;  // unit, robot frame
  double half_width;
  double front;  // the robot's front edge along `direction`
};

std::optional<Corridor> corridorOf(const Twist& motion, const ObstacleStopOptions& o) {
  const Vec2 v(motion.vx, motion.vy);
  if (v.norm() < kStill) return std::nullopt;
  return Corridor{v.normalized(), o.robot_radius + o.side_margin, o.robot_radius};
}

// Gap from the front to p along the corridor, if p is in it (ahead of the robot's centre).
std::optional<double> gapTo(const Vec2& p, const Corridor& c) {
  const double along = p.dot(c.direction);
  const double lateral = std::abs(c.direction.x() * p.y() - c.direction.y() * p.x());
  if (along <= 0.0 || lateral > c.half_width) return std::nullopt;
  return along - c.front;
}

// True when the robot-frame point p, seen from `pose`, lies on a mapped wall.
bool onWall(const Vec2& p, const Pose2& pose, const WallGrid& walls, double tolerance) {
  const Vec2 world = compose(pose, Pose2{p.x(), p.y(), 0.0}).position();
  return walls.clearance(world, tolerance) < tolerance;
}

}  // namespace

double ObstacleStopOptions::stopDistance(double speed) const {
  return min_stop_distance + speed * reaction_time + speed * speed / (2.0 * max_decel);
}

void ObstacleStopOptions::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("ObstacleStopOptions: ") + what);
  };
  require(robot_radius > 0, "robot_radius must be positive");
  require(side_margin >= 0, "side_margin must not be negative");
  require(min_stop_distance >= 0, "min_stop_distance must not be negative");
  require(reaction_time >= 0, "reaction_time must not be negative");
  require(max_decel > 0, "max_decel must be positive");
  require(replan_after >= 0, "replan_after must not be negative");
  require(obstacle_radius >= 0, "obstacle_radius must not be negative");
  require(blockage_range >= 0, "blockage_range must not be negative");
  require(resume_distance >= min_stop_distance, "resume_distance must be at least min_stop_distance");
  require(map_tolerance >= 0, "map_tolerance must not be negative");
}

std::vector<Vec2> scanPoints(const LaserScan& scan) {
  std::vector<Vec2> points;
  points.reserve(scan.ranges.size());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < scan.range_min || r > scan.range_max) continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    points.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return points;
}

AheadCheck checkAhead(const LaserScan& scan, const Twist& motion, const ObstacleStopOptions& options,
                      const KnownWalls* known) {
  AheadCheck out;
  const auto corridor = corridorOf(motion, options);
  if (!corridor) return out;
  for (const Vec2& p : scanPoints(scan)) {
    const auto gap = gapTo(p, *corridor);
    if (!gap || (out.gap && *gap >= *out.gap)) continue;
    if (known && onWall(p, known->pose, known->walls, options.map_tolerance)) continue;
    out.gap = gap;
  }
  out.blocked = out.gap && *out.gap <= options.stopDistance(std::hypot(motion.vx, motion.vy));
  return out;
}

std::vector<Circle> blockageObstacles(const LaserScan& scan, const Twist& motion, const Pose2& pose,
                                      const ObstacleStopOptions& options, const WallGrid* walls) {
  std::vector<Circle> out;
  const auto corridor = corridorOf(motion, options);
  if (!corridor) return out;
  for (const Vec2& p : scanPoints(scan))
    if (const auto gap = gapTo(p, *corridor);
        gap && *gap <= options.blockage_range && !(walls && onWall(p, pose, *walls, options.map_tolerance))) {
      const Pose2 world = compose(pose, Pose2{p.x(), p.y(), 0.0});
      out.push_back({world.position(), options.obstacle_radius});
    }
  return out;
}

StopAction BlockageMonitor::update(TimeMs now, bool blocked) {
  if (!blocked) {
    blocked_since_.reset();
    return StopAction::Go;
  }
  if (!blocked_since_) blocked_since_ = now;
  if (now - *blocked_since_ < replan_after_) return StopAction::Wait;
  blocked_since_ = now;  // give the new plan its own full wait before the next replan
  return StopAction::Replan;
}

}  // namespace cobot::navigation
