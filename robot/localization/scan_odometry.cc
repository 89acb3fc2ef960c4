#include "robot/localization/scan_odometry.h"

#include "robot/localization/scan.h"

#include <cmath>
#include <stdexcept>

namespace cobot::localization {

namespace {

// Splits points[first..last] where it bends, appending a fitted segment per straight piece.
void splitAndFit(const std::vector<Vec2>& p, std::size_t first, std::size_t last, double tolerance,
                 std::size_t min_points, std::vector<Segment>& out) {
  if (last + 1 - first < min_points) return;
  const Segment chord{p[first], p[last]};
  std::size_t worst = first;
  double worst_d = 0.0;
  for (std::size_t i = first + 1; i < last; ++i)
    if (const double d = distancePointToSegment(p[i], chord); d > worst_d) worst_d = d, worst = i;
  if (worst_d > tolerance) {
    splitAndFit(p, first, worst, tolerance, min_points, out);
    splitAndFit(p, worst, last, tolerance, min_points, out);
    return;
  }
  // Total least squares: the line through the centroid along the points' main direction.
  Vec2 mean = Vec2::Zero();
  for (std::size_t i = first; i <= last; ++i) mean += p[i];
  mean /= static_cast<double>(last + 1 - first);
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (std::size_t i = first; i <= last; ++i) scatter += (p[i] - mean) * (p[i] - mean).transpose();
  const double angle = 0.5 * std::atan2(2.0 * scatter(0, 1), scatter(0, 0) - scatter(1, 1));
  const Vec2 dir(std::cos(angle), std::sin(angle));
  out.push_back({mean + dir * dir.dot(p[first] - mean), mean + dir * dir.dot(p[last] - mean)});
}

}  // namespace

std::vector<Segment> scanSegments(const std::vector<Vec2>& points, double max_gap, double max_gap_per_m,
                                  double tolerance, std::size_t min_points) {
  std::vector<Segment> out;
  std::size_t start = 0;
  for (std::size_t i = 1; i <= points.size(); ++i) {
    const bool gap =
        i == points.size() ||
        (points[i] - points[i - 1]).norm() > max_gap + max_gap_per_m * std::max(points[i - 1].norm(), points[i].norm());
    if (!gap) continue;
    if (i - start >= 2) splitAndFit(points, start, i - 1, tolerance, min_points, out);
    start = i;
  }
  return out;
}

std::optional<std::string> ScanOdometryOptions::validate() const {
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  auto nonnegative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  if (match.gates.empty() || !positive(match.point_sigma) || !positive(match.robust_scale) ||
      !positive(match.inlier_distance) || match.max_iterations < 1)
    return "match: gates must not be empty; sigmas, inlier_distance and max_iterations must be > 0";
  for (double g : match.gates)
    if (!positive(g)) return "match.gates must all be > 0";
  if (max_points < 3) return "max_points must be at least 3";
  if (!nonnegative(max_gap) || !nonnegative(max_gap_per_m) || !positive(line_tolerance) || line_min_points < 2)
    return "max_gap and max_gap_per_m must be >= 0, line_tolerance > 0, line_min_points >= 2";
  if (!nonnegative(keyframe_distance) || !nonnegative(keyframe_angle))
    return "keyframe_distance and keyframe_angle must be >= 0";
  if (!(min_inlier_fraction >= 0.0 && min_inlier_fraction <= 1.0)) return "min_inlier_fraction must be in [0, 1]";
  if (!nonnegative(heading_search) || !positive(heading_step) || !positive(heading_search_inlier))
    return "heading_search must be >= 0, heading_step and heading_search_inlier > 0";
  if (!positive(odom_xy_min) || !positive(odom_theta_min) || !nonnegative(odom_xy_per_m) ||
      !nonnegative(odom_theta_per_rad))
    return "odometry prior: minima must be > 0 and rates >= 0";
  return std::nullopt;
}

namespace {
ScanOdometryOptions validated(ScanOdometryOptions options) {
  if (auto reason = options.validate()) throw std::invalid_argument("ScanOdometryOptions: " + *reason);
  return options;
}
}  // namespace

ScanOdometry::ScanOdometry(ScanOdometryOptions options) : options_(validated(std::move(options))) {}

Pose2 ScanOdometry::add(const std::vector<Vec2>& points, const Pose2& odom) {
  constexpr double kGridCell = 0.5;
  auto make_key = [&](const Pose2& pose) {
    key_pose_ = pose;
    key_odom_ = odom;
    key_map_.emplace(scanSegments(points, options_.max_gap, options_.max_gap_per_m, options_.line_tolerance,
                                  options_.line_min_points),
                     kGridCell);
  };
  last_quality_.reset();
  if (!started_) {
    started_ = true;
    make_key(Pose2{});
    return key_pose_;
  }
  const Pose2 odometry = between(key_odom_, odom);
  const auto matched_points = thinned(points, options_.max_points);
  MatchOptions scoring = options_.match;
  scoring.inlier_distance = options_.heading_search_inlier;
  Pose2 guess = odometry;
  double best = -1.0;
  const int steps = static_cast<int>(options_.heading_search / options_.heading_step);
  for (int k = -steps; k <= steps; ++k) {
    const Pose2 candidate{odometry.x, odometry.y, odometry.theta + k * options_.heading_step};
    const double score = evaluateScan(*key_map_, matched_points, candidate, Pose2{}, scoring).inlier_fraction;
    if (score > best) best = score, guess = candidate;
  }
  const double d = std::hypot(guess.x, guess.y);
  const double xy = options_.odom_xy_min + options_.odom_xy_per_m * d;
  const double th = options_.odom_theta_min + options_.odom_theta_per_rad * (std::abs(guess.theta) + d);
  const auto m =
      matchScan(*key_map_, matched_points, guess, PosePrior{0, odometry, {xy, xy, th}}, Pose2{}, options_.match);
  const bool good = m.quality.inlier_fraction >= options_.min_inlier_fraction;
  if (good) last_quality_ = m.quality;
  const Pose2 relative = good ? m.pose : odometry;
  const Pose2 pose = compose(key_pose_, relative);
  if (!good || std::hypot(relative.x, relative.y) >= options_.keyframe_distance ||
      std::abs(relative.theta) >= options_.keyframe_angle)
    make_key(pose);
  return pose;
}

}  // namespace cobot::localization
