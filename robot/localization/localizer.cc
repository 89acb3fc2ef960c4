#include "robot/localization/localizer.h"

#include "robot/localization/correlative_search.h"
#include "robot/localization/distance_field.h"
#include "robot/localization/segment_index.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace cobot::localization {

std::string_view toString(LocalizationState state) {
  switch (state) {
    case LocalizationState::Ok: return "ok";
    case LocalizationState::Uncertain: return "uncertain";
    case LocalizationState::Lost: return "lost";
    case LocalizationState::Recovering: return "recovering";
  }
  return "lost";
}

std::optional<std::string> LocalizerOptions::validate() const {
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  auto nonnegative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  auto fraction = [](double v) { return v >= 0.0 && v <= 1.0; };
  if (max_points < 3) return "max_points must be at least 3";
  if (!positive(grid_cell)) return "grid_cell must be > 0";
  if (!positive(match.point_sigma) || !positive(match.robust_scale))
    return "match.point_sigma and match.robust_scale must be > 0";
  if (match.gates.empty()) return "match.gates must not be empty";
  for (double g : match.gates)
    if (!positive(g)) return "match.gates must all be > 0";
  if (!(match.max_incidence > 0.0 && match.max_incidence < std::numbers::pi / 2))
    return "match.max_incidence must be in (0, pi/2)";
  if (!positive(match.inlier_distance)) return "match.inlier_distance must be > 0";
  if (match.max_iterations < 1) return "match.max_iterations must be >= 1";
  if (!positive(node_distance) || !positive(node_angle)) return "node_distance and node_angle must be > 0";
  if (window_size < 1) return "window_size must be >= 1";
  if (!positive(window_prior_xy) || !positive(window_prior_theta) || !positive(initial_xy) || !positive(initial_theta))
    return "window_prior_* and initial_* sigmas must be > 0";
  if (!positive(odom_xy_min) || !positive(odom_theta_min) || !nonnegative(odom_xy_per_m) ||
      !nonnegative(odom_theta_per_rad) || !nonnegative(odom_theta_per_m))
    return "odometry noise: minima must be > 0 and rates >= 0";
  if (!fraction(ok_inlier_fraction) || !fraction(poor_inlier_fraction) || !fraction(recovered_inlier_fraction) ||
      !fraction(max_beyond_fraction))
    return "inlier and beyond fractions must be in [0, 1]";
  if (poor_inlier_fraction > ok_inlier_fraction) return "poor_inlier_fraction must be <= ok_inlier_fraction";
  if (lost_after < 0) return "lost_after must be >= 0";
  if (!positive(field_resolution) || !positive(field_max_distance))
    return "field_resolution and field_max_distance must be > 0";
  if (search_points < 3) return "search_points must be at least 3";
  if (!nonnegative(min_clearance)) return "min_clearance must be >= 0";
  if (!nonnegative(local_radius) || !nonnegative(local_angle)) return "local_radius and local_angle must be >= 0";
  if (!positive(local_step) || !positive(local_angle_step) || !positive(local_sigma) || !positive(global_step) ||
      !positive(global_angle_step) || !positive(global_sigma))
    return "search steps and sigmas must be > 0";
  if (global_budget < 1) return "global_budget must be >= 1";
  if (refine_candidates < 1) return "refine_candidates must be >= 1";
  if (!fraction(global_margin) || !fraction(hypothesis_margin))
    return "global_margin and hypothesis_margin must be in [0, 1]";
  if (hypothesis_strikes < 1 || verify_scans < 1) return "hypothesis_strikes and verify_scans must be >= 1";
  if (!positive(verify_distance) || !positive(verify_angle)) return "verify_distance and verify_angle must be > 0";
  if (!fraction(verify_beyond)) return "verify_beyond must be in [0, 1]";
  if (verify_timeout <= 0) return "verify_timeout must be > 0";
  return std::nullopt;
}

namespace {

struct Node {
  Pose2 pose;
  Pose2 odom;
  std::vector<Vec2> points;
};

// Candidates closer than this would refine to the same pose; refining both wastes the budget.
constexpr double kCandidateSeparation = 0.5;       // metres
constexpr double kCandidateAngleSeparation = 0.3;  // radians

LocalizerOptions validated(LocalizerOptions options) {
  if (auto reason = options.validate()) throw std::invalid_argument("LocalizerOptions: " + *reason);
  return options;
}

}  // namespace

struct Localizer::Impl {
  explicit Impl(const Map& map, LocalizerOptions o)
      : options(validated(std::move(o))),
        index(map.walls(), options.grid_cell),
        field(map.walls(), options.field_resolution, options.field_max_distance) {
    given = {options.initial_xy, options.initial_theta};
    covariance = initialCovariance();
  }

  LocalizerOptions options;
  SegmentIndex index;
  DistanceField field;

  std::deque<std::pair<TimeMs, Pose2>> odometry;  // recent, for interpolation at scan stamps
  std::deque<Node> window;
  bool have_pose = false;
  Pose2 pose;       // the estimate at the latest scan (or setPose) ...
  Pose2 pose_odom;  // ... and the odometry pose then
  Eigen::Matrix3d covariance;
  MatchQuality quality;
  LocalizationState state = LocalizationState::Lost;
  TimeMs last_good = 0;
  TimeMs stamp = 0;
  PoseSigma given;  // how far off the pose of the last setPose() may be

  // A whole-floor search in progress, for the scan it started with.
  std::unique_ptr<CorrelativeSearch> global;
  std::vector<Vec2> global_points;
  Pose2 global_odom;

  // The whole-floor search's answers being told apart on later scans.
  struct Hypothesis {
    Pose2 pose;  // at `odom`
    Pose2 odom;
    int strikes = 0;
    int scans = 0;        // matched on since the search
    double beyond = 0.0;  // sum over those scans of the fraction seen through walls
  };
  std::vector<Hypothesis> hypotheses;
  std::vector<Hypothesis> carried;  // still undecided when the time was up: kept for the next search
  bool unique_answer = false;       // the search's best beat every other answer by global_margin
  bool contested = false;           // a hypothesis was dropped that fit about as well as those left
  TimeMs verifying_since = 0;
  Pose2 verify_odom;  // odometry at the latest verification
  double verify_travelled = 0.0, verify_turned = 0.0;

  Eigen::Matrix3d initialCovariance() const {
    return Eigen::Vector3d(given.xy * given.xy, given.xy * given.xy, given.theta * given.theta).asDiagonal();
  }

  Eigen::Vector3d motionSigma(const Pose2& delta) const {
    const double d = std::hypot(delta.x, delta.y);
    const double xy = options.odom_xy_min + options.odom_xy_per_m * d;
    const double th =
        options.odom_theta_min + options.odom_theta_per_rad * std::abs(delta.theta) + options.odom_theta_per_m * d;
    return {xy, xy, th};
  }

  Pose2 odomAt(TimeMs t) const {
    if (odometry.empty()) return {};
    if (t <= odometry.front().first) return odometry.front().second;
    if (t >= odometry.back().first) return odometry.back().second;
    auto after =
        std::lower_bound(odometry.begin(), odometry.end(), t, [](const auto& e, TimeMs v) { return e.first < v; });
    const auto before = std::prev(after);
    const double u = static_cast<double>(t - before->first) / static_cast<double>(after->first - before->first);
    const Pose2& a = before->second;
    const Pose2& b = after->second;
    return {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y),
            normalizeAngle(a.theta + u * normalizeAngle(b.theta - a.theta))};
  }

  Pose2 latestOdom() const { return odometry.empty() ? Pose2{} : odometry.back().second; }

  void reset(const Pose2& p, const Pose2& odom, TimeMs now) {
    window.clear();
    global.reset();
    hypotheses.clear();
    carried.clear();
    pose = p;
    pose_odom = odom;
    have_pose = true;
    last_good = now;
  }

  bool good(const MatchQuality& q) const {
    return q.inlier_fraction >= options.ok_inlier_fraction ||
           (q.inlier_fraction >= options.poor_inlier_fraction && q.beyond_fraction <= options.max_beyond_fraction);
  }

  void addScan(const ScanData& scan, TimeMs now) {
    stamp = std::max(stamp, scan.stamp);
    auto points = scanPoints(scan, options.sensor, options.max_points);
    const Pose2 odom = odomAt(scan.stamp);
    if (points.size() < 3) return;  // nothing to match; odometry carries the estimate
    if (!have_pose || state == LocalizationState::Lost || state == LocalizationState::Recovering) {
      recover(std::move(points), odom, now);
      return;
    }
    track(std::move(points), odom, now);
  }

  void track(std::vector<Vec2> points, const Pose2& odom, TimeMs now) {
    const bool fresh = window.empty();
    const Pose2& anchor = fresh ? pose : window.back().pose;
    const Pose2& anchor_odom = fresh ? pose_odom : window.back().odom;
    const Pose2 delta = between(anchor_odom, odom);
    const Pose2 predicted = compose(anchor, delta);
    Eigen::Vector3d sigma = motionSigma(delta);
    sigma += fresh ? Eigen::Vector3d(given.xy, given.xy, given.theta)
                   : Eigen::Vector3d(options.window_prior_xy, options.window_prior_xy, options.window_prior_theta);
    const auto match =
        matchScan(index, points, predicted, PosePrior{0, predicted, sigma}, options.sensor, options.match);
    quality = match.quality;
    pose_odom = odom;
    if (quality.inlier_fraction < options.poor_inlier_fraction) {
      pose = predicted;
      covariance = Eigen::Vector3d(sigma.cwiseProduct(sigma)).asDiagonal();
    } else {
      pose = match.pose;
      if (match.covariance) covariance = *match.covariance;
    }
    if (good(quality)) {
      state = LocalizationState::Ok;
      last_good = now;
    } else {
      state = now - last_good >= options.lost_after ? LocalizationState::Lost : LocalizationState::Uncertain;
      return;  // poor matches must not enter the window
    }
    const Pose2 moved = fresh ? Pose2{} : between(window.back().odom, odom);
    if (fresh || std::hypot(moved.x, moved.y) >= options.node_distance || std::abs(moved.theta) >= options.node_angle)
      addNode(Node{pose, odom, std::move(points)});
  }

  void addNode(Node node) {
    window.push_back(std::move(node));
    if (window.size() > options.window_size) window.pop_front();
    if (window.size() < 2) return;
    WindowProblem problem;
    for (const auto& n : window) {
      problem.poses.push_back(n.pose);
      problem.scans.push_back(&n.points);
    }
    for (int i = 0; i + 1 < static_cast<int>(window.size()); ++i) {
      const Pose2 delta = between(window[i].odom, window[i + 1].odom);
      problem.odometry.push_back({i, i + 1, delta, motionSigma(delta)});
    }
    // The oldest node keeps what earlier windows made of it.
    problem.priors.push_back(
        {0, window.front().pose, {options.window_prior_xy, options.window_prior_xy, options.window_prior_theta}});
    const auto solved = solveWindow(index, problem, options.sensor, options.match);
    for (std::size_t i = 0; i < window.size(); ++i) window[i].pose = solved.poses[i];
    pose = window.back().pose;
    quality = solved.quality.back();
    if (solved.covariance) covariance = *solved.covariance;
  }

  bool acceptable(const MatchQuality& q) const {
    return q.inlier_fraction >= options.recovered_inlier_fraction && q.beyond_fraction <= options.max_beyond_fraction;
  }

  static double fit(const ScanMatch& m) { return m.quality.inlier_fraction; }
  static bool distinct(const Pose2& a, const Pose2& b) {
    return (a.position() - b.position()).norm() > kCandidateSeparation ||
           std::abs(normalizeAngle(a.theta - b.theta)) > kCandidateAngleSeparation;
  }

  // The search's candidates after refinement by the matcher, best first: the best one if it
  // fits well enough, and every distinct other within `margin` of it. Empty if the best does
  // not fit well enough.
  std::vector<ScanMatch> candidates(const CorrelativeSearch& search, const std::vector<Vec2>& points,
                                    double margin) const {
    std::vector<ScanMatch> refined;
    for (const auto& c : search.best(options.refine_candidates, kCandidateSeparation, kCandidateAngleSeparation))
      refined.push_back(matchScan(index, points, c.pose, std::nullopt, options.sensor, options.match));
    std::stable_sort(refined.begin(), refined.end(), [](const auto& a, const auto& b) { return fit(a) > fit(b); });
    if (refined.empty() || !acceptable(refined.front().quality)) return {};
    std::vector<ScanMatch> out;
    for (const auto& m : refined) {
      if (fit(m) < fit(refined.front()) - margin) break;
      if (std::all_of(out.begin(), out.end(), [&](const auto& o) { return distinct(o.pose, m.pose); }))
        out.push_back(m);
    }
    return out;
  }

  // The best candidate if it fits well enough and no distinct other fits as well.
  std::optional<ScanMatch> refine(const CorrelativeSearch& search, const std::vector<Vec2>& points) const {
    auto found = candidates(search, points, 0.0);
    if (found.size() != 1) return std::nullopt;
    return found.front();
  }

  // Follows the whole-floor hypotheses to this scan; accepts the last one left once it has
  // proved itself, gives up on all of them when none is left, when the last one only outlived
  // rivals that fit about as well (it did not clearly win), or when the time is up.
  void verify(std::vector<Vec2> points, const Pose2& odom, TimeMs now) {
    const Pose2 moved = between(verify_odom, odom);
    verify_travelled += std::hypot(moved.x, moved.y);
    verify_turned += std::abs(moved.theta);
    verify_odom = odom;
    std::vector<ScanMatch> matched;
    double best = 0.0;
    for (const auto& h : hypotheses) {
      // Held by odometry like a tracked pose, so that none slides along a corridor.
      const Pose2 delta = between(h.odom, odom);
      const Pose2 predicted = compose(h.pose, delta);
      const Eigen::Vector3d sigma =
          motionSigma(delta) +
          Eigen::Vector3d(options.window_prior_xy, options.window_prior_xy, options.window_prior_theta);
      matched.push_back(
          matchScan(index, points, predicted, PosePrior{0, predicted, sigma}, options.sensor, options.match));
      best = std::max(best, fit(matched.back()));
    }
    std::vector<Hypothesis> kept;
    std::vector<ScanMatch> kept_matches;
    std::vector<MatchQuality> dropped;
    for (std::size_t i = 0; i < hypotheses.size(); ++i) {
      Hypothesis h = hypotheses[i];
      const MatchQuality& q = matched[i].quality;
      h.pose = matched[i].pose;
      h.odom = odom;
      ++h.scans;
      h.beyond += q.beyond_fraction;
      // People hide walls but never show what is behind one: seeing through walls speaks
      // against a pose whatever the others do.
      if (q.inlier_fraction < best - options.global_margin || q.beyond_fraction > options.max_beyond_fraction ||
          q.inlier_fraction < options.poor_inlier_fraction)
        ++h.strikes;
      if (h.strikes >= options.hypothesis_strikes) {
        dropped.push_back(q);
        continue;
      }
      // Two that have come to the same pose are one.
      auto same = std::find_if(kept.begin(), kept.end(), [&](const auto& k) { return !distinct(k.pose, h.pose); });
      if (same != kept.end()) {
        same->strikes = std::min(same->strikes, h.strikes);
        continue;
      }
      kept.push_back(h);
      kept_matches.push_back(matched[i]);
    }
    hypotheses = std::move(kept);
    if (hypotheses.empty()) return;  // the next scan starts a new search
    const auto lead = std::max_element(kept_matches.begin(), kept_matches.end(), [](const auto& a, const auto& b) {
                        return fit(a) < fit(b);
                      })->quality;
    for (const auto& q : dropped)
      contested = contested || (q.inlier_fraction >= lead.inlier_fraction - options.global_margin &&
                                q.beyond_fraction <= lead.beyond_fraction + options.max_beyond_fraction);
    if (hypotheses.size() == 1) {
      const Hypothesis& h = hypotheses.front();
      if (contested) {
        hypotheses.clear();  // a look-alike family thinned out, not a winner: search again
        return;
      }
      const bool proved = (unique_answer && h.scans >= options.verify_scans) ||
                          verify_travelled >= options.verify_distance || verify_turned >= options.verify_angle;
      // A true pose sees through walls only by noise; a look-alike now and then.
      const bool clear = h.beyond <= options.verify_beyond * h.scans;
      if (proved && clear && acceptable(kept_matches.front().quality)) {
        accept(kept_matches.front(), std::move(points), odom, now);
        return;
      }
    }
    // Time is up and several are left: a new search from a newer scan, these kept beside its
    // answers (the truth is often among them, and a search alone may not find it again).
    if (now - verifying_since >= options.verify_timeout) carried = std::exchange(hypotheses, {});
  }

  void accept(const ScanMatch& m, std::vector<Vec2> points, const Pose2& odom, TimeMs now) {
    reset(m.pose, odom, now);
    quality = m.quality;
    if (m.covariance) covariance = *m.covariance;
    state = LocalizationState::Ok;
    addNode(Node{m.pose, odom, std::move(points)});
  }

  void recover(std::vector<Vec2> points, const Pose2& odom, TimeMs now) {
    if (state == LocalizationState::Lost && have_pose) {
      // Near the last good pose first: that is where a slip or a small kidnap leaves the robot.
      const Pose2 centre = compose(pose, between(pose_odom, odom));
      SearchRegion region;
      region.min = centre.position() - Vec2(options.local_radius, options.local_radius);
      region.max = centre.position() + Vec2(options.local_radius, options.local_radius);
      region.theta_center = centre.theta;
      region.theta_half_width = options.local_angle;
      region.step = options.local_step;
      region.angle_step = options.local_angle_step;
      CorrelativeSearch local(field, thinned(points, options.search_points), region, options.local_sigma,
                              options.min_clearance);
      local.run(local.size());
      if (auto found = refine(local, points)) {
        accept(*found, std::move(points), odom, now);
        return;
      }
    }
    state = LocalizationState::Recovering;
    if (!hypotheses.empty()) {
      verify(std::move(points), odom, now);
      return;
    }
    if (!global) {
      SearchRegion region;
      region.min = field.min();
      region.max = field.max();
      region.theta_half_width = std::numbers::pi;
      region.step = options.global_step;
      region.angle_step = options.global_angle_step;
      global_points = points;
      global_odom = odom;
      global = std::make_unique<CorrelativeSearch>(field, thinned(points, options.search_points), region,
                                                   options.global_sigma, options.min_clearance);
    }
    if (!global->run(options.global_budget)) return;
    const auto found = candidates(*global, global_points, options.hypothesis_margin);
    global.reset();  // whatever it found, a next search starts from a newer scan
    // The robot moved while the search ran: each answer is carried forward and told apart from
    // the others on this scan and the next ones.
    for (const auto& m : found) hypotheses.push_back({m.pose, global_odom, 0, 0});
    // The old rule's answer: one clearly better than the rest.
    unique_answer = carried.empty() &&
                    (found.size() == 1 || (found.size() > 1 && fit(found[1]) < fit(found[0]) - options.global_margin));
    if (!hypotheses.empty())
      for (auto& h : std::exchange(carried, {})) hypotheses.push_back({h.pose, h.odom, 0, 0});
    verifying_since = now;
    verify_odom = odom;  // what the robot did while the search ran does not test its answers
    verify_travelled = verify_turned = 0.0;
    contested = false;
    if (!hypotheses.empty()) verify(std::move(points), odom, now);
  }
};

Localizer::Localizer(const Map& map, LocalizerOptions options)
    : impl_(std::make_unique<Impl>(map, std::move(options))) {}
Localizer::~Localizer() = default;

const LocalizerOptions& Localizer::options() const { return impl_->options; }

void Localizer::setPose(const Pose2& pose, TimeMs now, std::optional<PoseSigma> sigma) {
  auto& s = *impl_;
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta))
    throw std::invalid_argument("Localizer::setPose: the pose must be finite");
  const PoseSigma given = sigma.value_or(PoseSigma{s.options.initial_xy, s.options.initial_theta});
  if (!(given.xy > 0.0 && std::isfinite(given.xy)) || !(given.theta > 0.0 && std::isfinite(given.theta)))
    throw std::invalid_argument("Localizer::setPose: sigma.xy and sigma.theta must be > 0");
  s.given = given;
  s.reset({pose.x, pose.y, normalizeAngle(pose.theta)}, s.latestOdom(), now);
  s.covariance = s.initialCovariance();
  s.quality = {};
  s.state = LocalizationState::Uncertain;
  s.stamp = std::max(s.stamp, now);
}

void Localizer::addOdometry(const Pose2& odom_pose, TimeMs stamp) {
  auto& s = *impl_;
  if (!s.odometry.empty() && stamp <= s.odometry.back().first) return;
  s.odometry.emplace_back(stamp, odom_pose);
  // Scans arrive a little after their stamp; a few seconds of history is plenty.
  while (s.odometry.size() > 2 && s.odometry.front().first < stamp - 5 * kSecondMs) s.odometry.pop_front();
  s.stamp = std::max(s.stamp, stamp);
}

void Localizer::addScan(const ScanData& scan, TimeMs now) { impl_->addScan(scan, now); }

Estimate Localizer::estimate() const {
  const auto& s = *impl_;
  Estimate e;
  e.pose = compose(s.pose, between(s.pose_odom, s.latestOdom()));
  e.covariance = s.covariance;
  e.quality = s.quality;
  e.state = s.state;
  e.stamp = s.stamp;
  return e;
}

}  // namespace cobot::localization
