#include "robot/localization/correlative_search.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace cobot::localization {

CorrelativeSearch::CorrelativeSearch(const DistanceField& field, std::vector<Vec2> points, const SearchRegion& region,
                                     double sigma, double min_clearance)
    : field_(field), points_(std::move(points)) {
  if (!(region.step > 0.0) || !(region.angle_step > 0.0) || !(sigma > 0.0))
    throw std::invalid_argument("CorrelativeSearch: steps and sigma must be > 0");
  for (double y = region.min.y(); y <= region.max.y() + 1e-9; y += region.step)
    for (double x = region.min.x(); x <= region.max.x() + 1e-9; x += region.step)
      if (field_.at({x, y}) >= min_clearance) positions_.emplace_back(x, y);
  const double half = std::min(region.theta_half_width, std::numbers::pi);
  const int n = static_cast<int>(std::floor(half / region.angle_step));
  const bool full_circle = half >= std::numbers::pi - 1e-9;
  for (int i = -n; i <= n; ++i) {
    if (full_circle && i == n && n * region.angle_step >= std::numbers::pi - 1e-9) break;
    thetas_.push_back(normalizeAngle(region.theta_center + i * region.angle_step));
  }
  const int cm = static_cast<int>(std::ceil(field_.maxDistance() * 100.0)) + 1;
  likelihood_.resize(cm);
  for (int i = 0; i < cm; ++i) {
    const double d = i / 100.0;
    likelihood_[i] = std::exp(-d * d / (2.0 * sigma * sigma));
  }
  best_score_.assign(positions_.size(), -1.0f);
  best_theta_.assign(positions_.size(), 0.0f);
  if (points_.empty() || positions_.empty()) next_theta_ = thetas_.size();
}

bool CorrelativeSearch::run(std::size_t budget) {
  const double inv_n = points_.empty() ? 0.0 : 1.0 / static_cast<double>(points_.size());
  while (budget > 0 && !done()) {
    // Rotating the scan once per heading makes each pose a sum of table lookups.
    if (next_position_ == 0) {
      const double c = std::cos(thetas_[next_theta_]), s = std::sin(thetas_[next_theta_]);
      rotated_.resize(points_.size());
      for (std::size_t i = 0; i < points_.size(); ++i)
        rotated_[i] = {c * points_[i].x() - s * points_[i].y(), s * points_[i].x() + c * points_[i].y()};
    }
    const std::size_t end = std::min(positions_.size(), next_position_ + budget);
    for (std::size_t p = next_position_; p < end; ++p) {
      double sum = 0.0;
      for (const Vec2& q : rotated_) sum += likelihood_[static_cast<std::size_t>(field_.at(positions_[p] + q) * 100.0)];
      const float score = static_cast<float>(sum * inv_n);
      if (score > best_score_[p]) {
        best_score_[p] = score;
        best_theta_[p] = static_cast<float>(thetas_[next_theta_]);
      }
    }
    budget -= end - next_position_;
    next_position_ = end;
    if (next_position_ == positions_.size()) {
      next_position_ = 0;
      ++next_theta_;
    }
  }
  return done();
}

std::vector<ScoredPose> CorrelativeSearch::best(std::size_t count, double separation, double angle_separation) const {
  std::vector<std::size_t> order(positions_.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return best_score_[a] > best_score_[b]; });
  std::vector<ScoredPose> out;
  for (std::size_t i : order) {
    if (out.size() >= count || best_score_[i] < 0.0f) break;
    const Pose2 pose{positions_[i].x(), positions_[i].y(), best_theta_[i]};
    const bool distinct = std::none_of(out.begin(), out.end(), [&](const ScoredPose& o) {
      return (o.pose.position() - pose.position()).norm() < separation &&
             std::abs(normalizeAngle(o.pose.theta - pose.theta)) < angle_separation;
    });
    if (distinct) out.push_back({pose, best_score_[i]});
  }
  return out;
}

}  // namespace cobot::localization
