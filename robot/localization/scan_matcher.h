// Point-to-line scan matching against wall segments: each laser point is tied to the visible
// wall it most likely hit and the pose (or a sliding window of poses joined by odometry) is
// moved to bring the points onto those walls' lines, under a robust loss so that people and
// other unmapped things do not pull it. Solved with Ceres (SuiteSparse for windows); Ceres
// stays inside the .cc file.
#pragma once

#include "common/geometry.h"
#include "robot/localization/segment_index.h"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace cobot::localization {

struct MatchOptions {
  double point_sigma = 0.05;  // metres: spread of a point's distance to its wall's line
  double robust_scale = 0.1;  // metres: Cauchy loss scale; points farther count less and less
  // Association radius in metres for each round of (associate, solve), coarse to fine.
  std::vector<double> gates = {0.6, 0.3, 0.15};
  double max_incidence = 1.4;    // radians between beam and wall normal; more oblique is dropped
  double inlier_distance = 0.1;  // metres from a visible wall for a point to count as explained
  int max_iterations = 15;       // Ceres iterations per round
  bool covariance = true;        // compute the newest pose's covariance
};

// How well a scan fits the map at a pose.
struct MatchQuality {
  int points = 0;
  int inliers = 0;
  double inlier_fraction = 0.0;  // inliers / points
  double mean_error = 0.0;       // mean distance of the inliers to their walls, metres
  // Points the laser could not have seen from this pose: a wall lies in front of them (by more
  // than twice the inlier distance). Unmapped things only ever hide walls, so at the true pose
  // this stays near zero however many people stand around, while a wrong pose sees through walls.
  double beyond_fraction = 0.0;
};

// A Gaussian belief about one node's pose (sigma: x, y in metres, theta in radians).
struct PosePrior {
  int node = 0;
  Pose2 mean;
  Eigen::Vector3d sigma{0.1, 0.1, 0.1};
};

// Measured motion from node `from` to node `to`, in `from`'s frame.
struct OdometryFactor {
  int from = 0;
  int to = 1;
  Pose2 delta;
  Eigen::Vector3d sigma{0.05, 0.05, 0.05};
};

struct WindowProblem {
  std::vector<Pose2> poses;                     // initial guesses, oldest first
  std::vector<const std::vector<Vec2>*> scans;  // robot-frame points per node (may be empty)
  std::vector<OdometryFactor> odometry;
  std::vector<PosePrior> priors;
};

struct WindowResult {
  std::vector<Pose2> poses;
  std::vector<MatchQuality> quality;          // per node, at the solved poses
  std::optional<Eigen::Matrix3d> covariance;  // of the newest pose, if asked and computable
};

// `sensor` is the laser's pose in the robot frame (beams start there, for visibility).
WindowResult solveWindow(const SegmentIndex& map, const WindowProblem& problem, const Pose2& sensor,
                         const MatchOptions& options);

struct ScanMatch {
  Pose2 pose;
  MatchQuality quality;
  std::optional<Eigen::Matrix3d> covariance;
};

// One pose: a window of a single node, with an optional prior (its `node` is ignored).
ScanMatch matchScan(const SegmentIndex& map, const std::vector<Vec2>& points, const Pose2& initial,
                    const std::optional<PosePrior>& prior, const Pose2& sensor, const MatchOptions& options);

// How well `points` fit the map at `pose`, without moving it.
MatchQuality evaluateScan(const SegmentIndex& map, const std::vector<Vec2>& points, const Pose2& pose,
                          const Pose2& sensor, const MatchOptions& options);

}  // namespace cobot::localization
