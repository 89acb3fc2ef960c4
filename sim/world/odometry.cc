#include "sim/world/odometry.h"

#include <cmath>
#include <stdexcept>

namespace cobot::sim {

void OdometryConfig::validate() const {
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) throw std::invalid_argument("odometry.rate_hz must be in (0, 1000]");
  if (!(translation_noise >= 0.0)) throw std::invalid_argument("odometry.translation_noise must be >= 0");
  if (!(rotation_noise >= 0.0)) throw std::invalid_argument("odometry.rotation_noise must be >= 0");
  if (!(rotation_per_translation >= 0.0)) throw std::invalid_argument("odometry.rotation_per_translation must be >= 0");
}

OdometryIntegrator::OdometryIntegrator(OdometryConfig config, std::uint64_t seed) : config_(config), rng_(seed) {
  config_.validate();
}

void OdometryIntegrator::integrate(const Pose2& m) {
  const double d = std::hypot(m.x, m.y), a = std::abs(m.theta);
  std::normal_distribution<double> unit(0.0, 1.0);
  // Always three draws, so that the stream stays aligned whether or not the robot moved.
  const double n_along = unit(rng_), n_across = unit(rng_), n_rot = unit(rng_);
  const double sigma_t = config_.translation_noise * std::sqrt(d);
  const double sigma_r = std::sqrt(config_.rotation_noise * config_.rotation_noise * a +
                                   config_.rotation_per_translation * config_.rotation_per_translation * d);
  Pose2 noisy = m;
  if (d > 0.0) {
    const double ux = m.x / d, uy = m.y / d;
    noisy.x += sigma_t * (n_along * ux - n_across * uy);
    noisy.y += sigma_t * (n_along * uy + n_across * ux);
  }
  noisy.theta += sigma_r * n_rot;
  pose_ = compose(pose_, noisy);
}

}  // namespace cobot::sim
