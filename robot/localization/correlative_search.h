// Brute-force pose search for recovery: every pose on an (x, y, theta) grid is scored by how
// close the scan's points fall to the walls (a distance-field likelihood), and the best distinct
// poses are kept for refinement by the scan matcher. The search can run in slices, so that a
// whole-floor search spreads over several scans.
#pragma once

#include "common/geometry.h"
#include "robot/localization/distance_field.h"

#include <cstddef>
#include <vector>

namespace cobot::localization {

struct SearchRegion {
  Vec2 min{0, 0};
  Vec2 max{0, 0};
  double theta_center = 0.0;
  double theta_half_width = 0.0;  // radians; pi or more covers every heading
  double step = 0.1;              // metres between positions
  double angle_step = 0.035;      // radians between headings
};

struct ScoredPose {
  Pose2 pose;
  double score = 0.0;  // mean point likelihood in [0, 1]
};

class CorrelativeSearch {
 public:
  // `points` in the robot frame; `sigma` the likelihood's width in metres; positions closer
  // than `min_clearance` to a wall are skipped (the robot cannot stand there).
  CorrelativeSearch(const DistanceField& field, std::vector<Vec2> points, const SearchRegion& region, double sigma,
                    double min_clearance);

  // Scores up to `budget` more poses; true once the whole region has been scored.
  bool run(std::size_t budget);
  bool done() const { return next_theta_ >= thetas_.size(); }
  std::size_t size() const { return thetas_.size() * positions_.size(); }

  // The best `count` poses found so far, best first, no two closer than `separation` metres
  // and `angle_separation` radians.
  std::vector<ScoredPose> best(std::size_t count, double separation, double angle_separation) const;

 private:
  const DistanceField& field_;
  std::vector<Vec2> points_;
  std::vector<Vec2> positions_;
  std::vector<double> thetas_;
  std::vector<double> likelihood_;  // by distance in centimetres
  std::vector<float> best_score_;   // per position, over the headings scored so far
  std::vector<float> best_theta_;
  std::vector<Vec2> rotated_;
  std::size_t next_theta_ = 0;
  std::size_t next_position_ = 0;
};

}  // namespace cobot::localization
