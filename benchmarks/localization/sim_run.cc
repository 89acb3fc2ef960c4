#include "benchmarks/localization/sim_run.h"

#include "benchmarks/localization/cpu_time.h"

#include "sim/world/world.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace cobot::localization::bench {
namespace {

constexpr TimeMs kStepMs = 20;
constexpr TimeMs kPeoplePeriod = 6 * kSecondMs;
constexpr TimeMs kPeoplePause = 2 * kSecondMs;

// A pose with room around it and walls all around within sight, so that the robot starts
// inside the building rather than in a wall or outside it.
bool roomy(const WallGrid& walls, const Vec2& p, double clearance) {
  if (walls.clearance(p, clearance) < clearance) return false;
  for (int k = 0; k < 8; ++k) {
    const double a = k * std::numbers::pi / 4;
    if (!walls.castRay(p, {std::cos(a), std::sin(a)}, 25.0)) return false;
  }
  return true;
}

Pose2 randomStart(const Map& map, const WallGrid& walls, std::mt19937_64& rng) {
  const auto b = map.bounds();
  std::uniform_real_distribution<double> ux(b.min.x(), b.max.x()), uy(b.min.y(), b.max.y()),
      ua(-std::numbers::pi, std::numbers::pi);
  for (int i = 0; i < 100000; ++i) {
    const Vec2 p(ux(rng), uy(rng));
    if (roomy(walls, p, 0.8)) return {p.x(), p.y(), ua(rng)};
  }
  throw std::runtime_error("no roomy start pose on map '" + map.name() + "'");
}

// Heads for open space: steers toward the most open direction ahead (chosen afresh every few
// seconds among the open ones, so that it takes different corridors and doors), slows near
// what is in front. Enough to roam a floor without a planner.
class Wanderer {
 public:
  explicit Wanderer(std::uint64_t seed) : rng_(seed) {}

  sim::Twist command(const sim::LaserScan& scan) {
    auto range = [&](std::size_t i) {
      return std::isfinite(scan.ranges[i]) ? static_cast<double>(scan.ranges[i]) : scan.range_max;
    };
    auto angle = [&](std::size_t i) { return scan.angle_min + static_cast<double>(i) * scan.angle_increment; };
    double front = scan.range_max;
    for (std::size_t i = 0; i < scan.ranges.size(); ++i)
      if (std::abs(angle(i)) < 0.5) front = std::min(front, range(i));
    if (front < 0.7) {  // boxed in: turn on the spot toward the open side
      if (turning_ == 0) turning_ = heading_ > 0 ? 1 : -1;
      return {0.0, 0.0, 0.9 * turning_};
    }
    turning_ = 0;
    if (scan.stamp >= next_choice_) {
      // Open directions: the widest beams (smoothed over +-5 beams) within 100 degrees.
      std::vector<std::pair<double, double>> open;
      for (std::size_t i = 5; i + 5 < scan.ranges.size(); ++i) {
        if (std::abs(angle(i)) > 1.75) continue;
        double r = 1e9;
        for (std::size_t k = i - 5; k <= i + 5; ++k) r = std::min(r, range(k));
        if (r > 2.5) open.emplace_back(angle(i), r);
      }
      if (!open.empty()) {
        std::uniform_int_distribution<std::size_t> pick(0, open.size() - 1);
        heading_ = open[pick(rng_)].first;
      } else {
        heading_ = 0.0;
      }
      next_choice_ = scan.stamp + 4000;
    }
    // The chosen direction is held in the world: turning toward it uses it up.
    const double omega = std::clamp(1.2 * heading_, -0.8, 0.8);
    heading_ -= omega * 0.1;
    return {std::clamp(0.5 * (front - 0.5), 0.15, 0.75), 0.0, omega};
  }

 private:
  std::mt19937_64 rng_;
  int turning_ = 0;
  double heading_ = 0.0;
  TimeMs next_choice_ = 0;
};

ScanData toScanData(const sim::LaserScan& s) {
  ScanData d;
  d.stamp = s.stamp;
  d.angle_min = s.angle_min;
  d.angle_increment = s.angle_increment;
  d.ranges = s.ranges;
  d.range_min = s.range_min;
  d.range_max = s.range_max;
  return d;
}

}  // namespace

RunResult simulateRun(const Map& map, const RunConfig& config) {
  sim::WorldOptions world_options;
  world_options.seed = config.seed;
  sim::World world(map, world_options);
  std::mt19937_64 rng(config.seed * 7919 + 17);

  sim::RobotConfig robot;
  robot.id = "r0";
  robot.start = randomStart(map, world.walls(), rng);
  robot.laser.range_noise = config.range_noise;
  robot.odometry.translation_noise = config.translation_noise;
  robot.odometry.rotation_noise = config.rotation_noise;
  if (auto refused = world.addRobot(robot)) throw std::runtime_error(refused->reason);

  // Passers-by start around the robot and take turns stepping in front of it.
  std::uniform_real_distribution<double> around(-4.0, 4.0);
  std::vector<std::string> people;
  for (int i = 0; i < config.people; ++i)
    for (int attempt = 0; attempt < 200; ++attempt) {
      const Vec2 p = robot.start.position() + Vec2(around(rng), around(rng));
      if (!roomy(world.walls(), p, 0.5)) continue;
      sim::PersonConfig person{.id = "p" + std::to_string(i), .start = {p.x(), p.y(), 0.0}};
      if (!world.addPerson(person)) {
        people.push_back(person.id);
        break;
      }
    }

  Localizer localizer(map, config.localizer);
  Wanderer wanderer(config.seed);
  RunResult result;
  if (config.known_start)
    localizer.setPose(robot.start, 0);
  else
    result.kidnapped_at = 0;
  Pose2 odom_offset;  // keeps the odometry continuous across a kidnap
  Pose2 last_odom;
  std::string id = robot.id;
  int bodies = 0;
  TimeMs good_since = -1;  // since when the estimate has been good after the kidnap

  for (TimeMs t = 0; t < config.duration; t += kStepMs) {
    // Every few seconds the next passer-by crosses in front of the robot, pauses, walks back.
    if (!people.empty() && t > 0) {
      const auto& who = people[static_cast<std::size_t>(t / kPeoplePeriod) % people.size()];
      if (t % kPeoplePeriod == 0) world.stepInFront(who, id);
      if (t % kPeoplePeriod == kPeoplePause) world.leave(who);
    }
    if (config.kidnap_at && !result.kidnapped_at && t >= *config.kidnap_at) {
      const Pose2 now_pose = world.robot(id)->pose;
      std::uniform_real_distribution<double> ua(-std::numbers::pi, std::numbers::pi);
      std::bernoulli_distribution sign(0.5);
      for (int attempt = 0; attempt < 500 && !result.kidnapped_at; ++attempt) {
        const double a = ua(rng);
        Pose2 to{now_pose.x + config.kidnap_distance * std::cos(a), now_pose.y + config.kidnap_distance * std::sin(a),
                 normalizeAngle(now_pose.theta + (sign(rng) ? 1 : -1) * config.kidnap_angle)};
        if (world.walls().clearance(to.position(), 0.5) < 0.5 ||
            world.walls().castRay(now_pose.position(), (to.position() - now_pose.position()).normalized(),
                                  config.kidnap_distance))
          continue;
        // The world moves bodies only by driving them: take the robot out and put it down
        // again under a new id (a body in the way puts it back where it was).
        world.removeRobot(id);
        sim::RobotConfig moved = robot;
        moved.id = id = "r" + std::to_string(++bodies);
        moved.start = to;
        const bool placed = !world.addRobot(moved);
        if (!placed) {
          moved.start = now_pose;
          world.addRobot(moved);
        }
        odom_offset = last_odom;  // the new body's odometry starts at the identity
        if (!placed) continue;
        result.kidnapped_at = t;
      }
    }
    const auto out = world.step(kStepMs);
    for (const auto& o : out.odometry) {
      last_odom = compose(odom_offset, o.pose);
      localizer.addOdometry(last_odom, o.stamp);
    }
    for (const auto& scan : out.scans) {
      world.command(id, wanderer.command(scan));
      const double start = threadCpuMs();
      localizer.addScan(toScanData(scan), out.now);
      const double cpu = threadCpuMs() - start;
      const auto e = localizer.estimate();
      Sample s{scan.stamp, world.robot(id)->pose, e.pose, e.state, cpu};
      result.samples.push_back(s);
      const bool good = std::hypot(s.truth.x - s.estimate.x, s.truth.y - s.estimate.y) < kGoodPosition &&
                        std::abs(normalizeAngle(s.truth.theta - s.estimate.theta)) < kGoodHeading &&
                        s.state == LocalizationState::Ok;
      if (result.kidnapped_at && !result.recovered_after && s.t > *result.kidnapped_at) {
        if (!good)
          good_since = -1;
        else if (good_since < 0)
          good_since = s.t;
        // Recovered once good for a full second; the time counts to the start of that second.
        if (good_since >= 0 && s.t - good_since >= kSecondMs)
          result.recovered_after = good_since - *result.kidnapped_at;
      }
    }
  }
  return result;
}

}  // namespace cobot::localization::bench
