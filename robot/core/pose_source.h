// Where the robot thinks it is, behind one small interface so the process can take its pose
// from wheel odometry (anchored at the start pose) or from the scan-matching Localizer with
// one flag, and be told where it is by an operator. Pure: odometry and scans come in with
// their stamps.
#pragma once

#include "common/geometry.h"
#include "common/map.h"
#include "common/time.h"
#include "robot/localization/localizer.h"
#include "robot/localization/scan.h"

#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace cobot::robot {

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  // The wheel odometry's pose in its own frame at `stamp`.
  virtual void addOdometry(const Pose2& odom, TimeMs stamp) = 0;
  virtual void addScan(const localization::ScanData& scan, TimeMs now) = 0;
  // Starts again from `pose` (map frame) at the latest odometry: an operator's word on where the
  // robot is, within sigma_xy metres and sigma_theta radians (0: the source's default). The
  // caller checks it first (checkGivenPose).
  virtual void setPose(const Pose2& pose, TimeMs now, double sigma_xy, double sigma_theta) = 0;
  virtual Pose2 pose() const = 0;         // map frame
  virtual double confidence() const = 0;  // 0..1
  virtual bool lost() const = 0;
};

// Why a pose an operator gives for a robot on `map` cannot be taken (not a number, off the
// map, a sigma that is negative, not a number or wider than the limits below), or nothing.
inline constexpr double kMaxGivenSigmaXy = 50.0;                           // metres
inline constexpr double kMaxGivenSigmaTheta = 2 * 3.14159265358979323846;  // radians
std::optional<std::string> checkGivenPose(const Map& map, const Pose2& pose, double sigma_xy, double sigma_theta);

enum class PoseSourceKind { Odometry, Localization };
std::optional<PoseSourceKind> parsePoseSourceKind(std::string_view text);  // "odometry", "localization"

// Odometry: the first odometry pose is taken to be `start`; later ones move from there.
std::unique_ptr<PoseSource> makeOdometryPose(const Pose2& start);
// The Localizer on `map` (which must outlive it) with `options`, started at `start`. Throws
// std::invalid_argument for options that cannot work.
std::unique_ptr<PoseSource> makeLocalizerPose(const Map& map, const Pose2& start, TimeMs now,
                                              const localization::LocalizerOptions& options = {});

}  // namespace cobot::robot
