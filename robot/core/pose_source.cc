#include "robot/core/pose_source.h"

#include "robot/localization/localizer.h"

#include <spdlog/fmt/fmt.h>
#include <cmath>

namespace cobot::robot {

std::optional<PoseSourceKind> parsePoseSourceKind(std::string_view text) {
  if (text == "odometry") return PoseSourceKind::Odometry;
  if (text == "localization") return PoseSourceKind::Localization;
  return std::nullopt;
}

std::optional<std::string> checkGivenPose(const Map& map, const Pose2& pose, double sigma_xy, double sigma_theta) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta))
    return "the pose must be numbers, got (" + fmt::format("{}, {}, {}", pose.x, pose.y, pose.theta) + ")";
  const MapBounds b = map.bounds();
  if (pose.x < b.min.x() || pose.x > b.max.x() || pose.y < b.min.y() || pose.y > b.max.y())
    return fmt::format("({:.2f}, {:.2f}) is off map '{}', which spans x {:.2f}..{:.2f} and y {:.2f}..{:.2f} m", pose.x,
                       pose.y, map.name(), b.min.x(), b.max.x(), b.min.y(), b.max.y());
  // A sigma wider than the building (or than a turn) says nothing; it would only widen the
  // localizer's search past any use.
  if (!(sigma_xy >= 0.0 && sigma_xy <= kMaxGivenSigmaXy))
    return fmt::format("sigma_xy must be between 0 and {} m, got {}", kMaxGivenSigmaXy, sigma_xy);
  if (!(sigma_theta >= 0.0 && sigma_theta <= kMaxGivenSigmaTheta))
    return fmt::format("sigma_theta must be between 0 and {:.4f} rad, got {}", kMaxGivenSigmaTheta, sigma_theta);
  return std::nullopt;
}

namespace {

class OdometryPose final : public PoseSource {
 public:
  explicit OdometryPose(const Pose2& start) : pose_(start), start_(start) {}
  void addOdometry(const Pose2& odom, TimeMs) override {
    if (!first_) first_ = odom;
    last_ = odom;
    pose_ = compose(start_, between(*first_, odom));
  }
  void addScan(const localization::ScanData&, TimeMs) override {}
  void setPose(const Pose2& pose, TimeMs, double, double) override {
    start_ = pose;
    first_ = last_;
    pose_ = pose;
  }
  Pose2 pose() const override { return pose_; }
  double confidence() const override { return 1.0; }  // dead reckoning claims nothing better
  bool lost() const override { return false; }

 private:
  Pose2 pose_;
  Pose2 start_;
  std::optional<Pose2> first_;
  std::optional<Pose2> last_;
};

class LocalizerPose final : public PoseSource {
 public:
  LocalizerPose(const Map& map, const Pose2& start, TimeMs now, const localization::LocalizerOptions& options)
      : localizer_(map, options) {
    localizer_.setPose(start, now);
  }
  void addOdometry(const Pose2& odom, TimeMs stamp) override { localizer_.addOdometry(odom, stamp); }
  void addScan(const localization::ScanData& scan, TimeMs now) override { localizer_.addScan(scan, now); }
  void setPose(const Pose2& pose, TimeMs now, double sigma_xy, double sigma_theta) override {
    const auto& o = localizer_.options();
    localizer_.setPose(pose, now,
                       localization::PoseSigma{sigma_xy > 0.0 ? sigma_xy : o.initial_xy,
                                               sigma_theta > 0.0 ? sigma_theta : o.initial_theta});
  }
  Pose2 pose() const override { return localizer_.estimate().pose; }
  double confidence() const override {
    switch (localizer_.estimate().state) {
      case localization::LocalizationState::Ok: return 1.0;
      case localization::LocalizationState::Uncertain: return 0.5;
      default: return 0.0;
    }
  }
  bool lost() const override {
    const auto state = localizer_.estimate().state;
    return state == localization::LocalizationState::Lost || state == localization::LocalizationState::Recovering;
  }

 private:
  localization::Localizer localizer_;
};

}  // namespace

std::unique_ptr<PoseSource> makeOdometryPose(const Pose2& start) { return std::make_unique<OdometryPose>(start); }

std::unique_ptr<PoseSource> makeLocalizerPose(const Map& map, const Pose2& start, TimeMs now,
                                              const localization::LocalizerOptions& options) {
  return std::make_unique<LocalizerPose>(map, start, now, options);
}

}  // namespace cobot::robot
