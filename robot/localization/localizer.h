// Localization of one robot on a map of wall segments: laser scans are matched point-to-line
// against the walls, a short sliding window of recent poses joined by odometry is solved with
// Ceres (SuiteSparse), and between scans the estimate follows odometry. It reports how sure it
// is, notices when it is lost (poor matches for a while) and recovers by searching for the pose
// near the last good one, then over the whole floor; the whole floor's answers that fit about
// equally well (offices repeat) are followed over the next scans until one is left. A pure
// core: the caller passes time in.
#pragma once

#include "common/geometry.h"
#include "common/map.h"
#include "common/time.h"
#include "robot/localization/scan.h"
#include "robot/localization/scan_matcher.h"

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace cobot::localization {

enum class LocalizationState {
  Ok,          // the latest scans fit the map well
  Uncertain,   // recent scans fit poorly, or the pose has not been confirmed by a scan yet
  Lost,        // no good fit for a while; recovery starts with the next scan
  Recovering,  // searching the whole floor, a slice per scan, then telling its answers apart
};

std::string_view toString(LocalizationState state);

struct LocalizerOptions {
  Pose2 sensor;                  // the laser's pose in the robot frame
  std::size_t max_points = 120;  // laser points used per scan, spread over the beams
  double grid_cell = 0.5;        // metres, cells of the wall grid used for association
  MatchOptions match;            // point-to-line matching (see scan_matcher.h)

  // Sliding window: a new node when odometry has moved this far since the newest one.
  double node_distance = 0.3;        // metres
  double node_angle = 0.26;          // radians (15 degrees)
  std::size_t window_size = 6;       // nodes (>= 1); the oldest is held by a prior when it slides
  double window_prior_xy = 0.02;     // metres, sigma of that prior and of a node's pose
  double window_prior_theta = 0.01;  // radians
  double initial_xy = 0.5;           // metres, sigma of a pose given by setPose() without one
  double initial_theta = 0.3;        // radians

  // Odometry noise for a motion of d metres turning a radians:
  // sigma_xy = odom_xy_min + odom_xy_per_m * d; sigma_theta = odom_theta_min +
  // odom_theta_per_rad * |a| + odom_theta_per_m * d.
  double odom_xy_min = 0.01;
  double odom_xy_per_m = 0.03;  // the window holds along a bare corridor only by odometry (see RESULTS)
  double odom_theta_min = 0.005;
  double odom_theta_per_rad = 0.1;
  double odom_theta_per_m = 0.05;

  // Confidence, by the fraction of laser points within match.inlier_distance of a visible wall
  // and the fraction seen through a wall (MatchQuality::beyond_fraction). A match is Ok with
  // ok_inlier_fraction, or with poor_inlier_fraction when at most max_beyond_fraction of the
  // points are beyond walls (people hiding most of the few walls in sight of an open hall).
  double ok_inlier_fraction = 0.5;
  double poor_inlier_fraction = 0.25;  // below this the match is ignored and odometry carries on
  double max_beyond_fraction = 0.05;
  TimeMs lost_after = 1000;  // ms without an Ok match before Lost
  // A recovery candidate must explain this fraction and see through walls no more than above.
  double recovered_inlier_fraction = 0.6;

  // Recovery: correlative search on a distance field, then the best candidates refined.
  double field_resolution = 0.05;      // metres
  double field_max_distance = 0.5;     // metres, distances are clamped here
  std::size_t search_points = 40;      // laser points scored per candidate pose
  double min_clearance = 0.15;         // metres; positions nearer a wall are not candidates
  double local_radius = 1.5;           // metres around the last estimate
  double local_angle = 0.8;            // radians either side of the last heading
  double local_step = 0.1;             // metres
  double local_angle_step = 0.035;     // radians
  double local_sigma = 0.1;            // metres, likelihood width
  double global_step = 0.4;            // metres
  double global_angle_step = 0.087;    // radians
  double global_sigma = 0.35;          // metres, wider to match the coarser grid
  std::size_t global_budget = 60000;   // candidate poses scored per scan while recovering
  std::size_t refine_candidates = 20;  // best distinct candidates refined by the matcher
  // Offices repeat, and a look-alike room is worse than searching on. Every distinct answer of
  // the whole-floor search within hypothesis_margin (inlier fraction) of the best one is kept
  // as a hypothesis, followed by odometry and matched on each later scan. A scan strikes a
  // hypothesis that fits global_margin worse than the best one then, sees through walls (more
  // than max_beyond_fraction) or fits below poor_inlier_fraction; one with hypothesis_strikes
  // strikes is dropped. The last one left is accepted when it fits as recovered_inlier_fraction
  // asks, has seen through walls no more than verify_beyond on average, and either beat every
  // other answer of the search by global_margin and has been matched on verify_scans scans, or
  // kept fitting while the robot drove verify_distance or turned verify_angle after the search
  // (the truth may not be among the answers on a floor of many look-alikes: new views test the
  // one left). If it only outlived rivals that fitted about as well (within global_margin, and
  // within max_beyond_fraction in what they saw through walls), or none is left, the search
  // starts again; still several after verify_timeout, a new search whose answers join them.
  double global_margin = 0.1;
  double hypothesis_margin = 0.25;
  int hypothesis_strikes = 2;
  int verify_scans = 5;
  double verify_distance = 1.0;   // metres of odometry since the search
  double verify_angle = 1.57;     // radians
  double verify_beyond = 0.01;    // mean fraction of the points seen through walls
  TimeMs verify_timeout = 15000;  // ms

  // Why these options cannot work, or nothing if they can.
  std::optional<std::string> validate() const;
};

// How far off a given pose may be: standard deviations of position and heading (both > 0).
struct PoseSigma {
  double xy = 0.0;     // metres
  double theta = 0.0;  // radians
};

struct Estimate {
  Pose2 pose;                  // at the latest odometry time
  Eigen::Matrix3d covariance;  // of (x, y, theta)
  MatchQuality quality;        // of the latest scan at its matched pose
  LocalizationState state = LocalizationState::Lost;
  TimeMs stamp = 0;  // of the latest odometry or scan
};

class Localizer {
 public:
  // Throws std::invalid_argument if options.validate() finds a reason.
  explicit Localizer(const Map& map, LocalizerOptions options = {});
  ~Localizer();
  Localizer(const Localizer&) = delete;
  Localizer& operator=(const Localizer&) = delete;

  // Starts again from a known pose (the fleet file or an operator) at the latest odometry time,
  // forgetting the window, any recovery in progress and the old estimate: the next scans are
  // matched near `pose`, within `sigma` (default: options().initial_xy / initial_theta).
  // Without a pose, the first scans start a whole-floor search. Throws std::invalid_argument
  // for a non-finite pose or a sigma that is not > 0.
  void setPose(const Pose2& pose, TimeMs now, std::optional<PoseSigma> sigma = std::nullopt);
  // The wheel odometry's pose (any fixed frame) at `stamp`; stamps must not go backwards.
  void addOdometry(const Pose2& odom_pose, TimeMs stamp);
  // A laser scan; its odometry pose is interpolated at scan.stamp.
  void addScan(const ScanData& scan, TimeMs now);

  Estimate estimate() const;
  const LocalizerOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::localization
