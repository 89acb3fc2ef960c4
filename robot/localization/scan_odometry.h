// Scan-to-scan odometry: wheel odometry corrected by matching each laser scan point-to-line
// against a recent keyframe scan whose points are joined into segments. Used where there is no
// map (the MIT CSAIL log) to measure the scan matcher on real data.
#pragma once

#include "common/geometry.h"
#include "robot/localization/scan_matcher.h"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace cobot::localization {

struct ScanOdometryOptions {
  MatchOptions match{.point_sigma = 0.03,
                     .robust_scale = 0.05,
                     .gates = {0.5, 0.25, 0.1},
                     .max_incidence = 1.45,
                     .inlier_distance = 0.05,
                     .max_iterations = 15,
                     .covariance = false};
  std::size_t max_points = 180;  // points of the new scan matched
  double max_gap = 0.25;         // metres: neighbouring returns farther apart are not joined ...
  double max_gap_per_m = 0.03;   // ... plus this much per metre of range
  double line_tolerance = 0.03;  // metres a piece may bend before it is split
  std::size_t line_min_points = 4;
  double keyframe_distance = 0.3;    // metres moved since the keyframe before the scan becomes one
  double keyframe_angle = 0.17;      // radians
  double min_inlier_fraction = 0.3;  // worse matches fall back to wheel odometry
  // Before matching, headings within this of the odometry's are tried in steps and the matcher
  // starts from the one that explains most points: wheels slip in turns by more than the
  // matcher's association gates can bridge.
  double heading_search = 0.4;         // radians either side
  double heading_step = 0.01;          // radians
  double heading_search_inlier = 0.1;  // metres, inlier distance when scoring headings
  // The prior from wheel odometry: it holds the scan where walls leave a direction open (along a
  // corridor); its heading is kept loose because wheels slip in turns (the MIT log's by up to
  // 10 degrees a scan).
  double odom_xy_min = 0.01;        // metres
  double odom_xy_per_m = 0.05;      // metres per metre travelled
  double odom_theta_min = 0.05;     // radians
  double odom_theta_per_rad = 0.3;  // radians per radian turned and per metre travelled

  // Why these options cannot work, or nothing if they can.
  std::optional<std::string> validate() const;
};

// Line segments fitted to a scan's points (beam order, robot frame): runs of neighbouring points
// are split where they bend by more than `tolerance` (split-and-merge) and each piece of at least
// `min_points` becomes the least-squares line between its end points. Joining raw neighbours
// instead would give segments a few centimetres long whose directions are mostly range noise.
std::vector<Segment> scanSegments(const std::vector<Vec2>& points, double max_gap, double max_gap_per_m,
                                  double tolerance, std::size_t min_points);

class ScanOdometry {
 public:
  // Throws std::invalid_argument if options.validate() finds a reason.
  explicit ScanOdometry(ScanOdometryOptions options = {});

  // A scan (every return, robot frame, beam order) with its wheel odometry pose; returns the
  // corrected pose in the frame of the first scan.
  Pose2 add(const std::vector<Vec2>& points, const Pose2& odom);
  // How the latest scan matched its keyframe (empty for the first scan or a fallback).
  const std::optional<MatchQuality>& lastQuality() const { return last_quality_; }

 private:
  ScanOdometryOptions options_;
  bool started_ = false;
  Pose2 key_pose_;
  Pose2 key_odom_;
  std::optional<SegmentIndex> key_map_;
  std::optional<MatchQuality> last_quality_;
};

}  // namespace cobot::localization
