// Wheel odometry: the base's true motion integrated with noise that grows with the motion
// (a random walk per metre travelled and per radian turned), in the odometry frame that starts
// at the identity where the robot was created.
#pragma once

#include "common/geometry.h"
#include "common/time.h"
#include "sim/world/base.h"

#include <random>
#include <string>

namespace cobot::sim {

struct OdometryConfig {
  double rate_hz = 50.0;
  // Standard deviation of the error after one metre (or radian); variances grow linearly with
  // the distance (or angle), so a drift of k*sqrt(d) does not depend on the step size.
  double translation_noise = 0.02;         // m per sqrt(m), along and across the motion
  double rotation_noise = 0.02;            // rad per sqrt(rad) turned
  double rotation_per_translation = 0.01;  // rad per sqrt(m) travelled

  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct Odometry {
  std::string robot_id;
  TimeMs stamp = 0;
  Pose2 pose;   // odometry frame
  Twist twist;  // measured velocity, robot frame
  bool operator==(const Odometry&) const = default;
};

class OdometryIntegrator {
 public:
  OdometryIntegrator(OdometryConfig config, std::uint64_t seed);

  // Adds one true motion (robot frame at its start) with its noise.
  void integrate(const Pose2& true_motion);
  const Pose2& pose() const { return pose_; }
  const OdometryConfig& config() const { return config_; }

 private:
  OdometryConfig config_;
  std::mt19937_64 rng_;
  Pose2 pose_;
};

}  // namespace cobot::sim
