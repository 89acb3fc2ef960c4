#include "robot/localization/scan_odometry.h"

#include "robot/localization/scan.h"

#include <cmath>

namespace cobot::localization {

std::vector<Segment> connectScan(const std::vector<Vec2>& points, double max_gap, double max_gap_per_m) {
  std::vector<Segment> out;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double range = std::max(points[i - 1].norm(), points[i].norm());
    if ((points[i] - points[i - 1]).norm() <= max_gap + max_gap_per_m * range)
      out.push_back({points[i - 1], points[i]});
  }
  return out;
}

ScanOdometry::ScanOdometry(ScanOdometryOptions options) : options_(std::move(options)) {}

Pose2 ScanOdometry::add(const std::vector<Vec2>& points, const Pose2& odom) {
  constexpr double kGridCell = 0.5;
  auto make_key = [&](const Pose2& pose) {
    key_pose_ = pose;
    key_odom_ = odom;
    key_map_.emplace(connectScan(points, options_.max_gap, options_.max_gap_per_m), kGridCell);
  };
  last_quality_.reset();
  if (!started_) {
    started_ = true;
    make_key(Pose2{});
    return key_pose_;
  }
  const Pose2 guess = between(key_odom_, odom);
  const double d = std::hypot(guess.x, guess.y);
  const double xy = options_.odom_xy_min + options_.odom_xy_per_m * d;
  const double th = options_.odom_theta_min + options_.odom_theta_per_rad * (std::abs(guess.theta) + d);
  const auto m = matchScan(*key_map_, thinned(points, options_.max_points), guess,
                           PosePrior{0, guess, {xy, xy, th}}, Pose2{}, options_.match);
  const bool good = m.quality.inlier_fraction >= options_.min_inlier_fraction;
  if (good) last_quality_ = m.quality;
  const Pose2 relative = good ? m.pose : guess;
  const Pose2 pose = compose(key_pose_, relative);
  if (!good || std::hypot(relative.x, relative.y) >= options_.keyframe_distance ||
      std::abs(relative.theta) >= options_.keyframe_angle)
    make_key(pose);
  return pose;
}

}  // namespace cobot::localization
