#include "robot/dds/pose_source.h"

#include "robot/localization/localizer.h"

namespace cobot::robot {

std::optional<PoseSourceKind> parsePoseSourceKind(std::string_view text) {
  if (text == "odometry") return PoseSourceKind::Odometry;
  if (text == "localization") return PoseSourceKind::Localization;
  return std::nullopt;
}

namespace {

class OdometryPose final : public PoseSource {
 public:
  explicit OdometryPose(const Pose2& start) : pose_(start), start_(start) {}
  void addOdometry(const Pose2& odom, TimeMs) override {
    if (!first_) first_ = odom;
    pose_ = compose(start_, between(*first_, odom));
  }
  void addScan(const localization::ScanData&, TimeMs) override {}
  Pose2 pose() const override { return pose_; }
  double confidence() const override { return 1.0; }  // dead reckoning claims nothing better
  bool lost() const override { return false; }

 private:
  Pose2 pose_;
  Pose2 start_;
  std::optional<Pose2> first_;
};

class LocalizerPose final : public PoseSource {
 public:
  LocalizerPose(const Map& map, const Pose2& start, TimeMs now) : localizer_(map) { localizer_.setPose(start, now); }
  void addOdometry(const Pose2& odom, TimeMs stamp) override { localizer_.addOdometry(odom, stamp); }
  void addScan(const localization::ScanData& scan, TimeMs now) override { localizer_.addScan(scan, now); }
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

std::unique_ptr<PoseSource> makeLocalizerPose(const Map& map, const Pose2& start, TimeMs now) {
  return std::make_unique<LocalizerPose>(map, start, now);
}

}  // namespace cobot::robot
