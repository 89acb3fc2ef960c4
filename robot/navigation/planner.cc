#include "robot/navigation/planner.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

namespace cobot::navigation {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

Vec2 toVec(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1]};
}

void setVec(ob::State* s, const Vec2& p) {
  auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  v->values[0] = p.x();
  v->values[1] = p.y();
}

std::string metres(double m) {
  std::ostringstream out;
  out.precision(2);
  out << std::fixed << m << " m";
  return out.str();
}

// Exact: the swept disc of the robot against the wall segments. OMPL's default discrete
// validator samples states at 1% of the space's extent, which on a building-sized map is
// ~1 m and steps straight through a 10 cm wall.
class ExactMotionValidator final : public ob::MotionValidator {
 public:
  ExactMotionValidator(ob::SpaceInformation* si, const ClearanceMap& map, double clearance)
      : ob::MotionValidator(si), map_(map), clearance_(clearance) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = map_.isMotionFree(toVec(s1), toVec(s2), clearance_);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    // A free prefix stays free when shortened, so bisect on its length.
    const Vec2 a = toVec(s1), b = toVec(s2);
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 30 && (hi - lo) * (b - a).norm() > 1e-3; ++i) {
      const double mid = 0.5 * (lo + hi);
      (map_.isMotionFree(a, a + mid * (b - a), clearance_) ? lo : hi) = mid;
    }
    if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, lo, last_valid.first);
    last_valid.second = lo;
    return false;
  }

 private:
  const ClearanceMap& map_;
  double clearance_;
};

// Hands out the given milestones first (around wall ends: doorways and corners, where uniform
// samples rarely land and shortest paths bend), then uniform valid samples.
class MilestoneSampler final : public ob::ValidStateSampler {
 public:
  MilestoneSampler(const ob::SpaceInformation* si, std::vector<Vec2> seeds, std::size_t* failures)
      : ob::ValidStateSampler(si), seeds_(std::move(seeds)), failures_(failures), uniform_(si->allocStateSampler()) {
    name_ = "cobot_milestones";
  }

  bool sample(ob::State* state) override {
    if (next_ < seeds_.size()) {
      setVec(state, seeds_[next_++]);
      return true;
    }
    for (unsigned i = 0; i < attempts_; ++i) {
      uniform_->sampleUniform(state);
      if (si_->isValid(state)) return true;
    }
    ++*failures_;
    return false;
  }

  bool sampleNear(ob::State* state, const ob::State* near, double distance) override {
    for (unsigned i = 0; i < attempts_; ++i) {
      uniform_->sampleUniformNear(state, near, distance);
      if (si_->isValid(state)) return true;
    }
    ++*failures_;
    return false;
  }

 private:
  std::vector<Vec2> seeds_;
  std::size_t next_ = 0;
  std::size_t* failures_;
  ob::StateSamplerPtr uniform_;
};

// Candidate milestones around every wall end at the clearance plus an offset, thinned so no
// two are closer than `spacing`.
std::vector<Vec2> cornerMilestones(const ClearanceMap& map, const PlannerOptions& o) {
  const double reach = o.clearance() + o.corner_offset;
  const double cell = o.corner_spacing;
  std::unordered_set<long long> taken;
  auto key = [&](const Vec2& p) {
    const long long ix = static_cast<long long>(std::floor(p.x() / cell));
    const long long iy = static_cast<long long>(std::floor(p.y() / cell));
    return ix * 4'000'003LL + iy;
  };
  std::vector<Vec2> out;
  constexpr int kDirections = 8;
  for (const Segment& w : map.walls())
    for (const auto& [end, other] : {std::pair{w.a, w.b}, std::pair{w.b, w.a}}) {
      const Vec2 along = (end - other).norm() > 0 ? Vec2((end - other).normalized()) : Vec2(1, 0);
      const double base = std::atan2(along.y(), along.x());
      for (int k = 0; k < kDirections; ++k) {
        const double a = base + 2.0 * std::numbers::pi * k / kDirections;
        const Vec2 p = end + reach * Vec2(std::cos(a), std::sin(a));
        if (!map.isFree(p, o.clearance())) continue;
        if (taken.insert(key(p)).second) out.push_back(p);
      }
    }
  return out;
}

struct Link {
  std::uint32_t to;
  double length;
};

}  // namespace

void PlannerOptions::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("PlannerOptions: ") + what);
  };
  require(robot_radius > 0, "robot_radius must be positive");
  require(start_tolerance >= 0 && start_tolerance < robot_radius, "start_tolerance must be in [0, robot_radius)");
  require(margin >= 0, "margin must not be negative");
  require(milestones_per_m2 >= 0, "milestones_per_m2 must not be negative");
  require(corner_offset > 0, "corner_offset must be positive");
  require(corner_spacing > 0, "corner_spacing must be positive");
  require(connect_neighbors > 0, "connect_neighbors must be positive");
  require(shortcut_steps >= 0, "shortcut_steps must not be negative");
}

std::string_view toString(PlanError error) {
  switch (error) {
    case PlanError::StartInCollision: return "start_in_collision";
    case PlanError::GoalInCollision: return "goal_in_collision";
    case PlanError::Unreachable: return "unreachable";
  }
  return "unknown";
}

double pathLength(const std::vector<Vec2>& points) {
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

void seedPlanners(std::uint32_t seed) { ompl::RNG::setSeed(seed); }

struct GlobalPlanner::Impl {
  PlannerOptions options;
  ClearanceMap map;
  Vec2 lo, hi;  // planning bounds
  ob::SpaceInformationPtr si;
  std::unique_ptr<og::PathSimplifier> simplifier;
  std::vector<Vec2> nodes;
  std::vector<std::vector<Link>> links;
  std::size_t edges = 0;

  Impl(const Map& m, PlannerOptions o) : options(o), map(m) {
    options.validate();
    // OMPL reports every setup at INFO level; the robot's own log says what matters.
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const MapBounds wb = map.bounds(), mb = m.bounds();
    lo = wb.min.cwiseMin(mb.min);
    hi = wb.max.cwiseMax(mb.max);
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    for (int i = 0; i < 2; ++i) {
      bounds.setLow(i, lo[i]);
      bounds.setHigh(i, std::max(hi[i], lo[i] + 1e-3));
    }
    space->setBounds(bounds);
    si = std::make_shared<ob::SpaceInformation>(space);
    const double clearance = options.clearance();
    si->setStateValidityChecker(
        [this, clearance](const ob::State* s) { return si->satisfiesBounds(s) && map.isFree(toVec(s), clearance); });
    si->setMotionValidator(std::make_shared<ExactMotionValidator>(si.get(), map, clearance));
    std::size_t failures = 0;
    const std::vector<Vec2> corners = cornerMilestones(map, options);
    si->setValidStateSamplerAllocator([corners, &failures](const ob::SpaceInformation* s) {
      return std::make_shared<MilestoneSampler>(s, corners, &failures);
    });
    si->setup();
    buildRoadmap(corners.size(), failures);
    si->clearValidStateSamplerAllocator();
    simplifier = std::make_unique<og::PathSimplifier>(si);
  }

  void buildRoadmap(std::size_t corners, const std::size_t& failures) {
    const double area = (hi - lo).prod();
    const auto target = corners + static_cast<std::size_t>(options.milestones_per_m2 * area);
    // A map with no free space would never yield a sample: stop after a bounded number of
    // fruitless rounds rather than count forever.
    const std::size_t max_failures = 100 + target / 10;
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    og::PRMstar prm(si);
    prm.setProblemDefinition(pdef);
    prm.setup();
    prm.growRoadmap(
        ob::PlannerTerminationCondition([&] { return prm.milestoneCount() >= target || failures > max_failures; }));

    const auto& g = prm.getRoadmap();
    const auto state = boost::get(og::PRM::vertex_state_t(), g);
    nodes.resize(boost::num_vertices(g));
    for (auto [v, end] = boost::vertices(g); v != end; ++v) nodes[*v] = toVec(state[*v]);
    links.assign(nodes.size(), {});
    for (auto [e, end] = boost::edges(g); e != end; ++e) {
      const auto u = static_cast<std::uint32_t>(boost::source(*e, g));
      const auto v = static_cast<std::uint32_t>(boost::target(*e, g));
      const double length = (nodes[u] - nodes[v]).norm();
      links[u].push_back({v, length});
      links[v].push_back({u, length});
    }
    edges = boost::num_edges(g);
  }

  bool inBounds(const Vec2& p) const { return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all(); }

  // Roadmap milestones p sees with a free straight motion, nearest first, at most k of them.
  std::vector<Link> connect(const Vec2& p, double clearance) const {
    std::vector<std::uint32_t> order(nodes.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    const std::size_t tries = std::min<std::size_t>(order.size(), 4 * options.connect_neighbors);
    std::partial_sort(
        order.begin(), order.begin() + static_cast<std::ptrdiff_t>(tries), order.end(),
        [&](std::uint32_t a, std::uint32_t b) { return (nodes[a] - p).squaredNorm() < (nodes[b] - p).squaredNorm(); });
    std::vector<Link> out;
    for (std::size_t i = 0; i < tries && out.size() < static_cast<std::size_t>(options.connect_neighbors); ++i) {
      const std::uint32_t n = order[i];
      if (map.isMotionFree(p, nodes[n], clearance)) out.push_back({n, (nodes[n] - p).norm()});
    }
    return out;
  }

  // A* over the roadmap with the start and goal joined to it. Extra obstacles are checked
  // lazily on the edges the search relaxes.
  std::optional<std::vector<Vec2>> search(const Vec2& start, const Vec2& goal, const std::vector<Link>& from_start,
                                          const std::vector<Link>& to_goal, bool direct) const {
    if (direct) return std::vector<Vec2>{start, goal};
    const auto n = static_cast<std::uint32_t>(nodes.size());
    const std::uint32_t kStart = n, kGoal = n + 1;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::vector<double> cost(n + 2, kInf), goal_link(n, kInf);
    std::vector<std::uint32_t> parent(n + 2, kStart);
    std::vector<char> closed(n + 2, 0);
    for (const Link& l : to_goal) goal_link[l.to] = l.length;
    const bool obstacles = !map.obstacles().empty();
    auto position = [&](std::uint32_t v) { return v == kStart ? start : (v == kGoal ? goal : nodes[v]); };
    using Entry = std::pair<double, std::uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    auto relax = [&](std::uint32_t from, std::uint32_t to, double length) {
      const double c = cost[from] + length;
      if (c >= cost[to] || closed[to]) return;
      if (obstacles && !map.isMotionFreeOfObstacles(position(from), position(to), options.clearance())) return;
      cost[to] = c;
      parent[to] = from;
      open.push({c + (position(to) - goal).norm(), to});
    };
    cost[kStart] = 0.0;
    for (const Link& l : from_start) relax(kStart, l.to, l.length);
    while (!open.empty()) {
      const std::uint32_t u = open.top().second;
      open.pop();
      if (closed[u]) continue;
      closed[u] = 1;
      if (u == kGoal) break;
      if (goal_link[u] < kInf) relax(u, kGoal, goal_link[u]);
      for (const Link& l : links[u]) relax(u, l.to, l.length);
    }
    if (!closed[kGoal]) return std::nullopt;
    std::vector<Vec2> path;
    for (std::uint32_t v = kGoal; v != kStart; v = parent[v]) path.push_back(position(v));
    path.push_back(start);
    std::reverse(path.begin(), path.end());
    return path;
  }

  // Greedy string pulling: from each kept point, go on to the last point of the run that is
  // still in view.
  std::vector<Vec2> pull(const std::vector<Vec2>& path, double start_clearance) const {
    std::vector<Vec2> out{path.front()};
    std::size_t i = 0;
    while (i + 1 < path.size()) {
      const double c = i == 0 ? start_clearance : options.clearance();
      std::size_t j = i + 1;
      while (j + 1 < path.size() && map.isMotionFree(path[i], path[j + 1], c)) ++j;
      out.push_back(path[j]);
      i = j;
    }
    return out;
  }

  std::vector<Vec2> smooth(const std::vector<Vec2>& path) const {
    if (path.size() < 3) return path;
    og::PathGeometric geometric(si);
    ob::State* s = si->allocState();
    for (const Vec2& p : path) {
      setVec(s, p);
      geometric.append(s);
    }
    si->freeState(s);
    simplifier->shortcutPath(geometric, static_cast<unsigned>(options.shortcut_steps));
    std::vector<Vec2> out;
    for (const ob::State* st : geometric.getStates()) out.push_back(toVec(st));
    return out;
  }

  PlanResult plan(const Pose2& start_pose, const Pose2& goal_pose) const {
    const Vec2 start = start_pose.position(), goal = goal_pose.position();
    const double clearance = options.clearance();
    if (!inBounds(start)) return PlanFailure{PlanError::StartInCollision, "the start is off the map"};
    if (!inBounds(goal)) return PlanFailure{PlanError::GoalInCollision, "the goal is off the map"};
    // The robot may have been pushed closer than the clearance: it leaves with what it has.
    const double start_clearance = map.distance(start, clearance);
    if (start_clearance < options.robot_radius - options.start_tolerance)
      return PlanFailure{PlanError::StartInCollision, "the start is " + metres(start_clearance) +
                                                          " from a wall or obstacle, less than the robot's radius " +
                                                          metres(options.robot_radius) + " less the tolerance " +
                                                          metres(options.start_tolerance)};
    const double goal_clearance = map.distance(goal, clearance);
    if (goal_clearance < clearance)
      return PlanFailure{PlanError::GoalInCollision, "the goal is " + metres(goal_clearance) +
                                                         " from a wall or obstacle, less than the clearance " +
                                                         metres(clearance)};
    const bool direct = map.isMotionFree(start, goal, start_clearance);
    std::vector<Link> from_start, to_goal;
    if (!direct) {
      from_start = connect(start, start_clearance);
      if (from_start.empty())
        return PlanFailure{PlanError::Unreachable, "no free straight motion from the start to the roadmap"};
      to_goal = connect(goal, clearance);
      if (to_goal.empty())
        return PlanFailure{PlanError::Unreachable, "no free straight motion from the roadmap to the goal"};
    }
    auto path = search(start, goal, from_start, to_goal, direct);
    if (!path)
      return PlanFailure{PlanError::Unreachable,
                         "no path keeps " + metres(clearance) + " from the walls between start and goal"};
    Plan plan;
    plan.points = smooth(pull(*path, start_clearance));
    plan.goal_heading = goal_pose.theta;
    plan.length = pathLength(plan.points);
    return plan;
  }
};

GlobalPlanner::GlobalPlanner(const Map& map, PlannerOptions options) : impl_(std::make_unique<Impl>(map, options)) {}
GlobalPlanner::~GlobalPlanner() = default;
GlobalPlanner::GlobalPlanner(GlobalPlanner&&) noexcept = default;
GlobalPlanner& GlobalPlanner::operator=(GlobalPlanner&&) noexcept = default;

PlanResult GlobalPlanner::plan(const Pose2& start, const Pose2& goal, const std::vector<Circle>& obstacles) {
  impl_->map.setObstacles(obstacles);
  PlanResult result = impl_->plan(start, goal);
  impl_->map.setObstacles({});
  return result;
}

const PlannerOptions& GlobalPlanner::options() const { return impl_->options; }
const ClearanceMap& GlobalPlanner::clearanceMap() const { return impl_->map; }
std::size_t GlobalPlanner::roadmapMilestones() const { return impl_->nodes.size(); }
std::size_t GlobalPlanner::roadmapEdges() const { return impl_->edges; }

}  // namespace cobot::navigation
