#include "robot/localization/scan_matcher.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>

#include <array>
#include <cmath>

namespace cobot::localization {
namespace {

struct Association {
  Vec2 point;       // robot frame
  Vec2 normal;      // unit normal of the wall's line, world frame
  double offset;    // normal . (any point of the line)
  double distance;  // from the transformed point to the finite wall
};

Vec2 transform(const Pose2& pose, const Vec2& p) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return {pose.x + c * p.x() - s * p.y(), pose.y + s * p.x() + c * p.y()};
}

// Each point goes to the nearest wall within `gate` that the sensor can see and that the beam
// does not graze; points with none are left out (they are unmapped things or far off).
std::vector<Association> associate(const SegmentIndex& map, const std::vector<Vec2>& points, const Pose2& pose,
                                   const Pose2& sensor, double gate, double min_cos_incidence) {
  std::vector<Association> out;
  std::vector<int> candidates;
  const Vec2 origin = transform(pose, sensor.position());
  for (const Vec2& p : points) {
    const Vec2 q = transform(pose, p);
    const Vec2 beam = (q - origin).normalized();
    map.near(q, gate, candidates);
    std::optional<Association> best;
    for (int i : candidates) {
      const Segment& s = map.segments()[i];
      const double length = s.length();
      if (length < 1e-9) continue;
      const Vec2 closest = closestPointOnSegment(q, s);
      const double d = (q - closest).norm();
      if (d > gate || (best && d >= best->distance)) continue;
      const Vec2 normal = Vec2(-(s.b - s.a).y(), (s.b - s.a).x()) / length;
      if (std::abs(normal.dot(beam)) < min_cos_incidence) continue;
      if (!map.visible(origin, closest, i)) continue;
      best = Association{p, normal, normal.dot(s.a), d};
    }
    if (best) out.push_back(*best);
  }
  return out;
}

template <typename T>
T wrap(const T& angle) {
  using std::atan2, std::cos, std::sin;
  return atan2(sin(angle), cos(angle));
}

// Analytic: the residual is linear in the translation and needs one sin/cos for the rotation,
// which autodiff would carry as jets through every one of the hundreds of points.
class PointToLine final : public ceres::SizedCostFunction<1, 3> {
 public:
  PointToLine(const Association& a, double inv_sigma) : a_(a), inv_sigma_(inv_sigma) {}
  bool Evaluate(double const* const* parameters, double* residual, double** jacobians) const override {
    const double* pose = parameters[0];
    const double c = std::cos(pose[2]), s = std::sin(pose[2]);
    const double rx = c * a_.point.x() - s * a_.point.y(), ry = s * a_.point.x() + c * a_.point.y();
    residual[0] = (a_.normal.x() * (pose[0] + rx) + a_.normal.y() * (pose[1] + ry) - a_.offset) * inv_sigma_;
    if (jacobians && jacobians[0]) {
      jacobians[0][0] = a_.normal.x() * inv_sigma_;
      jacobians[0][1] = a_.normal.y() * inv_sigma_;
      jacobians[0][2] = (-a_.normal.x() * ry + a_.normal.y() * rx) * inv_sigma_;
    }
    return true;
  }

 private:
  Association a_;
  double inv_sigma_;
};

struct Odometry {
  Pose2 delta;
  Eigen::Vector3d inv_sigma;
  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    using std::cos, std::sin;
    const T c = cos(a[2]), s = sin(a[2]);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    residual[0] = (c * dx + s * dy - delta.x) * inv_sigma[0];
    residual[1] = (-s * dx + c * dy - delta.y) * inv_sigma[1];
    residual[2] = wrap(b[2] - a[2] - delta.theta) * inv_sigma[2];
    return true;
  }
};

struct Prior {
  Pose2 mean;
  Eigen::Vector3d inv_sigma;
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = (x[0] - mean.x) * inv_sigma[0];
    residual[1] = (x[1] - mean.y) * inv_sigma[1];
    residual[2] = wrap(x[2] - mean.theta) * inv_sigma[2];
    return true;
  }
};

Eigen::Vector3d inverted(const Eigen::Vector3d& sigma) { return sigma.cwiseInverse(); }

// The newest pose's block of the inverse Gauss-Newton Hessian at the solution, the loss
// included. A pseudo-inverse, so that a direction the walls leave open (a bare corridor) shows
// as a large variance rather than a failure. Cheaper than ceres::Covariance at this size.
std::optional<Eigen::Matrix3d> newestCovariance(ceres::Problem& problem, std::vector<std::array<double, 3>>& x) {
  ceres::Problem::EvaluateOptions eval;
  for (auto& block : x)
    if (problem.HasParameterBlock(block.data())) eval.parameter_blocks.push_back(block.data());
  if (eval.parameter_blocks.empty() || eval.parameter_blocks.back() != x.back().data()) return std::nullopt;
  ceres::CRSMatrix jacobian;
  if (!problem.Evaluate(eval, nullptr, nullptr, nullptr, &jacobian)) return std::nullopt;
  const int n = jacobian.num_cols;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  for (int r = 0; r < jacobian.num_rows; ++r)
    for (int i = jacobian.rows[r]; i < jacobian.rows[r + 1]; ++i)
      for (int j = jacobian.rows[r]; j < jacobian.rows[r + 1]; ++j)
        h(jacobian.cols[i], jacobian.cols[j]) += jacobian.values[i] * jacobian.values[j];
  const Eigen::MatrixXd inverse = h.completeOrthogonalDecomposition().pseudoInverse();
  return Eigen::Matrix3d(inverse.bottomRightCorner<3, 3>());
}

}  // namespace

MatchQuality evaluateScan(const SegmentIndex& map, const std::vector<Vec2>& points, const Pose2& pose,
                          const Pose2& sensor, const MatchOptions& options) {
  MatchQuality q;
  q.points = static_cast<int>(points.size());
  const auto assoc = associate(map, points, pose, sensor, options.inlier_distance, std::cos(options.max_incidence));
  q.inliers = static_cast<int>(assoc.size());
  double sum = 0.0;
  for (const auto& a : assoc) sum += a.distance;
  q.inlier_fraction = q.points > 0 ? static_cast<double>(q.inliers) / q.points : 0.0;
  q.mean_error = q.inliers > 0 ? sum / q.inliers : 0.0;
  const Vec2 origin = transform(pose, sensor.position());
  int beyond = 0;
  for (const Vec2& p : points) {
    const Vec2 beam = transform(pose, p) - origin;
    const double range = beam.norm() - 2.0 * options.inlier_distance;
    if (range > 0.0 && map.raycast(origin, beam.normalized(), range)) ++beyond;
  }
  q.beyond_fraction = q.points > 0 ? static_cast<double>(beyond) / q.points : 0.0;
  return q;
}

WindowResult solveWindow(const SegmentIndex& map, const WindowProblem& problem, const Pose2& sensor,
                         const MatchOptions& options) {
  const std::size_t n = problem.poses.size();
  std::vector<std::array<double, 3>> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = {problem.poses[i].x, problem.poses[i].y, problem.poses[i].theta};
  auto pose = [&](std::size_t i) { return Pose2{x[i][0], x[i][1], normalizeAngle(x[i][2])}; };

  ceres::Solver::Options solver;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  if (n > 1) {
    solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    solver.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  } else {
    solver.linear_solver_type = ceres::DENSE_QR;
  }
  const double min_cos = std::cos(options.max_incidence);
  const double inv_sigma = 1.0 / options.point_sigma;

  std::optional<Eigen::Matrix3d> covariance;
  for (std::size_t round = 0; round < options.gates.size(); ++round) {
    ceres::Problem::Options problem_options;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem ceres_problem(problem_options);
    ceres::CauchyLoss loss(options.robust_scale * inv_sigma);
    for (std::size_t i = 0; i < n; ++i) {
      if (!problem.scans[i]) continue;
      for (const auto& a : associate(map, *problem.scans[i], pose(i), sensor, options.gates[round], min_cos))
        ceres_problem.AddResidualBlock(new PointToLine(a, inv_sigma), &loss, x[i].data());
    }
    for (const auto& f : problem.odometry)
      ceres_problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<Odometry, 3, 3, 3>(new Odometry{f.delta, inverted(f.sigma)}), nullptr,
          x[f.from].data(), x[f.to].data());
    for (const auto& p : problem.priors)
      ceres_problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Prior, 3, 3>(new Prior{p.mean, inverted(p.sigma)}),
                                     nullptr, x[p.node].data());
    if (ceres_problem.NumResidualBlocks() == 0) break;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &ceres_problem, &summary);

    if (round + 1 == options.gates.size() && options.covariance) covariance = newestCovariance(ceres_problem, x);
  }

  WindowResult result;
  for (std::size_t i = 0; i < n; ++i) {
    result.poses.push_back(pose(i));
    result.quality.push_back(
        problem.scans[i] ? evaluateScan(map, *problem.scans[i], result.poses.back(), sensor, options) : MatchQuality{});
  }
  result.covariance = covariance;
  return result;
}

ScanMatch matchScan(const SegmentIndex& map, const std::vector<Vec2>& points, const Pose2& initial,
                    const std::optional<PosePrior>& prior, const Pose2& sensor, const MatchOptions& options) {
  WindowProblem problem;
  problem.poses = {initial};
  problem.scans = {&points};
  if (prior) {
    problem.priors.push_back(*prior);
    problem.priors.back().node = 0;
  }
  auto solved = solveWindow(map, problem, sensor, options);
  return {solved.poses[0], solved.quality[0], solved.covariance};
}

}  // namespace cobot::localization
