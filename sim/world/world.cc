#include "sim/world/world.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cobot::sim {
namespace {

// Each random stream (a robot's laser, its odometry, a person) is seeded from the world seed,
// the kind of stream and the owner's id, so that adding a robot never changes another's noise.
std::uint64_t streamSeed(std::uint64_t world_seed, std::uint32_t kind, std::string_view id) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a: stable across platforms, unlike std::hash
  for (char c : id) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  std::seed_seq seq{static_cast<std::uint32_t>(world_seed), static_cast<std::uint32_t>(world_seed >> 32), kind,
                    static_cast<std::uint32_t>(h), static_cast<std::uint32_t>(h >> 32)};
  std::uint32_t out[2];
  seq.generate(out, out + 2);
  return (static_cast<std::uint64_t>(out[0]) << 32) | out[1];
}

enum StreamKind : std::uint32_t { kLaserStream = 1, kOdometryStream = 2, kPersonStream = 3 };

template <typename T>
auto findById(T& items, std::string_view id) -> decltype(&items.front()) {
  for (auto& item : items)
    if (item.config.id == id) return &item;
  return nullptr;
}

const WorldOptions& validated(const WorldOptions& options) {
  options.validate();
  return options;
}

Refusal unknown(std::string_view what, std::string_view id) {
  return {"unknown " + std::string(what) + " '" + std::string(id) + "'"};
}

}  // namespace

TimeMs periodMs(double rate_hz) { return std::max<TimeMs>(1, std::llround(1000.0 / rate_hz)); }

void WorldOptions::validate() const {
  if (tick_ms < 1) throw std::invalid_argument("world.tick_ms must be at least 1");
  if (!(grid_cell > 0.0)) throw std::invalid_argument("world.grid_cell must be positive");
  if (!(ground_truth_rate_hz > 0.0)) throw std::invalid_argument("world.ground_truth_rate_hz must be positive");
  if (!(people_rate_hz > 0.0)) throw std::invalid_argument("world.people_rate_hz must be positive");
  if (!(in_front_distance > 0.0)) throw std::invalid_argument("world.in_front_distance must be positive");
}

Router straightLineRouter() {
  return [](const Vec2& from, const Vec2& to) -> std::optional<std::vector<Vec2>> {
    return std::vector<Vec2>{from, to};
  };
}

std::string_view toString(Activity activity) {
  switch (activity) {
    case Activity::Standing: return "standing";
    case Activity::Walking: return "walking";
    case Activity::Approaching: return "approaching";
    case Activity::InFront: return "in_front";
    case Activity::Leaving: return "leaving";
  }
  return "standing";
}

World::World(Map map, WorldOptions options, Router router)
    : map_(std::move(map)),
      options_(validated(options)),
      router_(std::move(router)),
      grid_(map_.walls(), options_.grid_cell) {
  if (!router_) throw std::invalid_argument("world: a router is required");
  next_ground_truth_ = firstDue(options_.ground_truth_rate_hz);
  next_people_ = firstDue(options_.people_rate_hz);
}

World::Robot::Robot(RobotConfig c, std::uint64_t odometry_seed, std::uint64_t laser_seed)
    : config(std::move(c)), pose(config.start), odometry(config.odometry, odometry_seed), laser_rng(laser_seed) {}

World::Person::Person(PersonConfig c, std::uint64_t seed)
    : config(std::move(c)), pose(config.start), return_to(config.start.position()), rng(seed) {}

TimeMs World::firstDue(double rate_hz) const {
  const TimeMs period = periodMs(rate_hz);
  return (now_ / period + 1) * period;
}

World::Robot* World::findRobot(std::string_view id) { return findById(robots_, id); }
const World::Robot* World::findRobot(std::string_view id) const { return findById(robots_, id); }
World::Person* World::findPerson(std::string_view id) { return findById(people_, id); }

bool World::overlapsAnything(const Vec2& p, double radius) const {
  if (grid_.clearance(p, radius) < radius) return true;
  for (const auto& r : robots_)
    if ((r.pose.position() - p).norm() < r.config.base.radius + radius) return true;
  for (const auto& q : people_)
    if ((q.pose.position() - p).norm() < q.config.radius + radius) return true;
  return false;
}

Outcome World::addRobot(RobotConfig config) {
  config.base.validate();
  config.laser.validate();
  config.odometry.validate();
  if (config.id.empty()) throw std::invalid_argument("robot id must not be empty");
  if (config.command_timeout_ms < 1) throw std::invalid_argument("robot.command_timeout_ms must be positive");
  // Collisions are checked at the end of each tick; a body that moves less than its radius per
  // tick cannot jump over a wall.
  if (config.base.max_speed * options_.tick_ms / 1000.0 >= config.base.radius)
    throw std::invalid_argument("robot '" + config.id + "': max_speed * tick exceeds its radius");
  if (findRobot(config.id)) return Refusal{"robot '" + config.id + "' exists already"};
  if (overlapsAnything(config.start.position(), config.base.radius))
    return Refusal{"robot '" + config.id + "' would start overlapping a wall or a body"};
  const auto odometry_seed = streamSeed(options_.seed, kOdometryStream, config.id);
  const auto laser_seed = streamSeed(options_.seed, kLaserStream, config.id);
  Robot robot(config, odometry_seed, laser_seed);
  robot.next_scan = firstDue(config.laser.rate_hz);
  robot.next_odometry = firstDue(config.odometry.rate_hz);
  robots_.push_back(std::move(robot));
  return std::nullopt;
}

Outcome World::removeRobot(std::string_view id) {
  const auto it = std::find_if(robots_.begin(), robots_.end(), [&](const Robot& r) { return r.config.id == id; });
  if (it == robots_.end()) return unknown("robot", id);
  robots_.erase(it);
  for (auto& p : people_)
    if (p.robot == id && (p.activity == Activity::Approaching || p.activity == Activity::InFront)) {
      p.activity = Activity::Standing;
      p.idle_since = now_;
    }
  return std::nullopt;
}

Outcome World::command(std::string_view id, const Twist& twist) {
  Robot* r = findRobot(id);
  if (!r) return unknown("robot", id);
  if (!r->running) return Refusal{"robot '" + std::string(id) + "' is stopped"};
  r->command = twist;
  r->command_at = now_;
  r->has_command = true;
  return std::nullopt;
}

Outcome World::stopRobot(std::string_view id) { return setRunning(id, false); }
Outcome World::restartRobot(std::string_view id) { return setRunning(id, true); }

Outcome World::setRunning(std::string_view id, bool running) {
  Robot* r = findRobot(id);
  if (!r) return unknown("robot", id);
  r->running = running;
  r->has_command = false;  // neither a dead nor a fresh process has sent anything yet
  return std::nullopt;
}

Outcome World::addPerson(PersonConfig config) {
  if (config.id.empty()) throw std::invalid_argument("person id must not be empty");
  if (!(config.radius > 0.0)) throw std::invalid_argument("person.radius must be positive");
  if (!(config.speed > 0.0)) throw std::invalid_argument("person.speed must be positive");
  if (config.speed * options_.tick_ms / 1000.0 >= config.radius)
    throw std::invalid_argument("person '" + config.id + "': speed * tick exceeds its radius");
  if (findPerson(config.id)) return Refusal{"person '" + config.id + "' exists already"};
  Person p(config, streamSeed(options_.seed, kPersonStream, config.id));
  p.idle_since = now_;
  people_.push_back(std::move(p));
  return std::nullopt;
}

Outcome World::removePerson(std::string_view id) {
  const auto it = std::find_if(people_.begin(), people_.end(), [&](const Person& p) { return p.config.id == id; });
  if (it == people_.end()) return unknown("person", id);
  people_.erase(it);
  return std::nullopt;
}

std::optional<Vec2> World::routableNear(const Vec2& p) const {
  constexpr double kReach = 1.0;  // metres: a person pressed against a door jamb still finds the lane
  return grid_.nearestInSight(p, kReach, [&](const Vec2& q) { return router_(q, q).has_value(); });
}

Outcome World::startRoute(Person& person, const Vec2& goal, Activity activity) {
  const Vec2 from = person.pose.position();
  auto route = router_(from, goal);
  if (!route) {
    const auto start = routableNear(from), end = routableNear(goal);
    if (start && end && (route = router_(*start, *end))) {
      if (*start != from) route->insert(route->begin(), from);
      if (*end != goal) route->push_back(goal);
    }
  }
  if (!route || route->empty())
    return Refusal{"no route for '" + person.config.id + "' from (" + std::to_string(from.x()) + ", " +
                   std::to_string(from.y()) + ") to (" + std::to_string(goal.x()) + ", " + std::to_string(goal.y()) +
                   ")"};
  person.route = std::move(*route);
  person.route_next = 0;
  person.activity = activity;
  return std::nullopt;
}

Outcome World::walkTo(std::string_view person, std::string_view place) {
  Person* p = findPerson(person);
  if (!p) return unknown("person", person);
  const Place* target = map_.findPlace(place);
  if (!target) return unknown("place", place);
  return startRoute(*p, target->pose.position(), Activity::Walking);
}

Outcome World::stepInFront(std::string_view person, std::string_view robot) {
  Person* p = findPerson(person);
  if (!p) return unknown("person", person);
  const Robot* r = findRobot(robot);
  if (!r) return unknown("robot", robot);
  const Vec2 from = p->pose.position();
  if (auto refused = startRoute(*p, spotAhead(*r, p->config.radius), Activity::Approaching)) return refused;
  p->robot = std::string(robot);
  p->return_to = from;
  return std::nullopt;
}

Outcome World::stand(std::string_view person) {
  Person* p = findPerson(person);
  if (!p) return unknown("person", person);
  p->activity = Activity::Standing;
  p->route.clear();
  p->idle_since = now_;
  return std::nullopt;
}

Outcome World::leave(std::string_view person, std::optional<std::string_view> place) {
  Person* p = findPerson(person);
  if (!p) return unknown("person", person);
  Vec2 goal = p->return_to;
  if (place) {
    const Place* target = map_.findPlace(*place);
    if (!target) return unknown("place", *place);
    goal = target->pose.position();
  }
  return startRoute(*p, goal, Activity::Leaving);
}

bool World::commandInForce(const Robot& r) const {
  return r.running && r.has_command && now_ - r.command_at <= r.config.command_timeout_ms;
}

Vec2 World::spotAhead(const Robot& robot, double person_radius) const {
  // Its path: where it is told to go, else where it is going, else where it faces.
  Vec2 local(1.0, 0.0);
  if (const Vec2 v(robot.command.vx, robot.command.vy); commandInForce(robot) && v.norm() > 0.05) {
    local = v.normalized();
  } else if (const Vec2 u(robot.twist.vx, robot.twist.vy); u.norm() > 0.05) {
    local = u.normalized();
  }
  const double c = std::cos(robot.pose.theta), s = std::sin(robot.pose.theta);
  const Vec2 dir(c * local.x() - s * local.y(), s * local.x() + c * local.y());
  double d = options_.in_front_distance;
  // Facing a wall: stand between the robot and the wall, never in or behind it (a robot turning
  // in a doorway can face a jamb closer than the two bodies need; she then stands close).
  if (auto hit = grid_.castRay(robot.pose.position(), dir, d + person_radius))
    d = std::min(std::max(robot.config.base.radius + person_radius, *hit - person_radius - 0.02), *hit - 0.05);
  return robot.pose.position() + d * dir;
}

StepOutput World::step(TimeMs dt_ms) {
  if (dt_ms < 0) throw std::invalid_argument("world.step: dt must be >= 0");
  StepOutput out;
  const TimeMs end = now_ + dt_ms;
  while (now_ < end) {
    const TimeMs next = std::min(end, (now_ / options_.tick_ms + 1) * options_.tick_ms);
    advance(static_cast<double>(next - now_) / 1000.0);
    now_ = next;
    emitDue(out);
  }
  out.now = now_;
  return out;
}

void World::advance(double dt) {
  for (auto& p : people_) movePerson(p, dt);
  // Robots move one after another, each against the others' latest positions: a fixed order
  // that keeps the world deterministic.
  for (auto& r : robots_) moveRobot(r, dt);
}

void World::moveRobot(Robot& r, double dt) {
  r.twist = accelerate(r.twist, commandInForce(r) ? r.command : Twist{}, r.config.base, dt);
  Pose2 m = motion(r.twist, dt);
  r.bumped = blocked(r, compose(r.pose, m).position());
  if (r.bumped) {
    m.x = m.y = 0.0;
    r.twist.vx = r.twist.vy = 0.0;
  }
  r.odometry.integrate(m);
  r.pose = compose(r.pose, m);
}

bool World::blocked(const Robot& robot, const Vec2& to) const {
  // A move is blocked when it ends overlapping something and gets closer to it; moving away
  // from a contact is always allowed, so a body never gets stuck on what it touches.
  const Vec2 from = robot.pose.position();
  const double radius = robot.config.base.radius;
  const double wall_to = grid_.clearance(to, radius);
  if (wall_to < radius && wall_to < grid_.clearance(from, radius)) return true;
  const auto collides = [&](const Vec2& c, double r) {
    const double d_to = (c - to).norm();
    return d_to < radius + r && d_to < (c - from).norm();
  };
  for (const auto& other : robots_)
    if (&other != &robot && collides(other.pose.position(), other.config.base.radius)) return true;
  for (const auto& p : people_)
    if (collides(p.pose.position(), p.config.radius)) return true;
  return false;
}

void World::movePerson(Person& p, double dt) {
  double budget = p.config.speed * dt;
  const auto walkToward = [&](const Vec2& target) {  // true when reached
    const Vec2 d = target - p.pose.position();
    const double len = d.norm();
    if (len > 1e-9) p.pose.theta = std::atan2(d.y(), d.x());
    if (len <= budget) {
      p.pose.x = target.x();
      p.pose.y = target.y();
      budget -= len;
      return true;
    }
    p.pose.x += d.x() / len * budget;
    p.pose.y += d.y() / len * budget;
    budget = 0.0;
    return false;
  };
  const auto followRoute = [&] {  // true when the route is done
    while (p.route_next < p.route.size() && budget > 0.0)
      if (walkToward(p.route[p.route_next])) ++p.route_next;
    return p.route_next >= p.route.size();
  };

  switch (p.activity) {
    case Activity::InFront: return;
    case Activity::Standing:
      if (p.config.wander && !map_.places().empty() && now_ - p.idle_since >= p.config.dwell_ms) {
        std::uniform_int_distribution<std::size_t> pick(0, map_.places().size() - 1);
        if (startRoute(p, map_.places()[pick(p.rng)].pose.position(), Activity::Walking)) p.idle_since = now_;
      }
      return;
    case Activity::Walking:
    case Activity::Leaving:
      if (followRoute()) {
        p.activity = Activity::Standing;
        p.idle_since = now_;
      }
      return;
    case Activity::Approaching: {
      const Robot* r = findRobot(p.robot);
      if (!r) {
        p.activity = Activity::Standing;
        p.idle_since = now_;
        return;
      }
      if (!followRoute()) return;
      // The route led to where the robot was heading; it has moved since, so close in on it,
      // straight when nothing is between them, else by a new route (never through a wall).
      const Vec2 spot = spotAhead(*r, p.config.radius);
      const Vec2 gap = spot - p.pose.position();
      if (gap.norm() > 1e-6 && grid_.castRay(p.pose.position(), gap.normalized(), gap.norm())) {
        if (startRoute(p, spot, Activity::Approaching)) {
          p.activity = Activity::Standing;  // no way to the robot: she waits where she is
          p.idle_since = now_;
        }
        return;
      }
      if (walkToward(spot)) {
        const Vec2 to_robot = r->pose.position() - p.pose.position();
        p.pose.theta = std::atan2(to_robot.y(), to_robot.x());
        p.activity = Activity::InFront;
      }
      return;
    }
  }
}

void World::emitDue(StepOutput& out) {
  std::vector<Circle> bodies;
  const auto collectBodies = [&] {
    if (!bodies.empty()) return;
    // The sensor sits at its own body's centre, which rayCircle ignores, so every robot's
    // body can be in the list.
    for (const auto& r : robots_) bodies.push_back({r.pose.position(), r.config.base.radius});
    for (const auto& p : people_) bodies.push_back({p.pose.position(), p.config.radius});
  };
  for (auto& r : robots_) {
    if (now_ >= r.next_odometry) {
      out.odometry.push_back({r.config.id, now_, r.odometry.pose(), r.twist});
      while (r.next_odometry <= now_) r.next_odometry += periodMs(r.config.odometry.rate_hz);
    }
    if (now_ >= r.next_scan) {
      collectBodies();
      LaserScan scan = simulateScan(grid_, bodies, r.pose, r.config.laser, r.laser_rng);
      scan.robot_id = r.config.id;
      scan.stamp = now_;
      out.scans.push_back(std::move(scan));
      while (r.next_scan <= now_) r.next_scan += periodMs(r.config.laser.rate_hz);
    }
  }
  if (now_ >= next_ground_truth_) {
    for (const auto& r : robots_) out.ground_truth.push_back({r.config.id, now_, r.pose});
    while (next_ground_truth_ <= now_) next_ground_truth_ += periodMs(options_.ground_truth_rate_hz);
  }
  if (now_ >= next_people_) {
    for (const auto& p : people_) out.people.push_back(stateOf(p));
    while (next_people_ <= now_) next_people_ += periodMs(options_.people_rate_hz);
  }
}

PersonState World::stateOf(const Person& p) const { return {p.config.id, now_, p.pose, p.config.radius, p.activity}; }

RobotState World::stateOf(const Robot& r) const {
  return {r.config.id, r.pose, r.twist, r.config.base.radius, r.running, r.bumped};
}

std::vector<RobotState> World::robots() const {
  std::vector<RobotState> out;
  for (const auto& r : robots_) out.push_back(stateOf(r));
  return out;
}

std::optional<RobotState> World::robot(std::string_view id) const {
  const Robot* r = findRobot(id);
  if (!r) return std::nullopt;
  return stateOf(*r);
}

std::vector<PersonState> World::people() const {
  std::vector<PersonState> out;
  for (const auto& p : people_) out.push_back(stateOf(p));
  return out;
}

}  // namespace cobot::sim
