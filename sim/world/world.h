// The simulated world of cobot-sim: N robots (omnidirectional bases with a round footprint, a
// planar laser and wheel odometry), passers-by who walk between places and can step in front
// of a robot, and the walls of the map. It is pure and deterministic for a given seed: the
// caller steps it by `step(dt_ms)` and gets back the sensor outputs that became due as plain
// structs, which a DDS adapter publishes; velocity commands go in through `command()`.
// Ground truth (robots(), StepOutput::ground_truth) is for evaluation only.
#pragma once

#include "common/geometry.h"
#include "common/map.h"
#include "common/time.h"
#include "common/wall_grid.h"
#include "sim/world/base.h"
#include "sim/world/laser.h"
#include "sim/world/odometry.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace cobot::sim {

struct RobotConfig {
  std::string id;
  Pose2 start;
  BaseLimits base;
  LaserConfig laser;
  OdometryConfig odometry;
  // A base stops (decelerating at its limits) when its last command is older than this,
  // like the watchdog of a real base.
  TimeMs command_timeout_ms = 500;
};

// A passer-by walks its route regardless of what is in the way (people step around robots);
// robots, though, cannot drive into a person.
struct PersonConfig {
  std::string id;
  Pose2 start;
  double radius = 0.25;
  double speed = 1.0;   // walking speed, m/s
  bool wander = false;  // when standing idle for dwell_ms, walk to a random place
  TimeMs dwell_ms = 10'000;
};

struct WorldOptions {
  std::uint64_t seed = 1;
  // Physics step. step(dt) gives identical results however it is split into calls, as long
  // as every dt is a multiple of tick_ms.
  TimeMs tick_ms = 10;
  double grid_cell = 1.0;  // metres, of the wall grid
  double ground_truth_rate_hz = 10.0;
  double people_rate_hz = 10.0;
  double in_front_distance = 0.8;  // robot centre to person centre when stepping in front

  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

// A walking route for a person from `from` to `to` (a polyline that starts at `from` and ends
// at `to`), or nullopt when there is none. A TravelOracle's path() fits. A router may keep a
// robot's clearance from walls and refuse an end inside it (router(p, p) is nullopt): people are
// narrower, so the world joins such an end to the nearest point the router takes by a short
// straight step (a spot in front of a robot that runs along a wall).
using Router = std::function<std::optional<std::vector<Vec2>>(const Vec2& from, const Vec2& to)>;
// The straight segment between the two points (walls are not considered).
Router straightLineRouter();

enum class Activity { Standing, Walking, Approaching, InFront, Leaving };
std::string_view toString(Activity activity);  // "standing", "walking", "approaching", ...

struct GroundTruth {
  std::string robot_id;
  TimeMs stamp = 0;
  Pose2 pose;
  bool operator==(const GroundTruth&) const = default;
};

struct PersonState {
  std::string id;
  TimeMs stamp = 0;
  Pose2 pose;
  double radius = 0.0;
  Activity activity = Activity::Standing;
  bool operator==(const PersonState&) const = default;
};

struct RobotState {
  std::string id;
  Pose2 pose;   // ground truth
  Twist twist;  // actual velocity, robot frame
  double radius = 0.0;
  bool running = true;  // false after stopRobot(): commands are ignored
  bool bumped = false;  // the last tick's translation was blocked by a wall or a body
  bool operator==(const RobotState&) const = default;
};

// What became due during one step(), in time order per robot.
struct StepOutput {
  TimeMs now = 0;
  std::vector<Odometry> odometry;
  std::vector<LaserScan> scans;
  std::vector<GroundTruth> ground_truth;
  std::vector<PersonState> people;
  bool operator==(const StepOutput&) const = default;
};

// Why a request to the world was not carried out.
struct Refusal {
  std::string reason;
};
using Outcome = std::optional<Refusal>;  // empty: done

class World {
 public:
  // Throws std::invalid_argument for invalid options.
  explicit World(Map map, WorldOptions options = {}, Router router = straightLineRouter());

  TimeMs now() const { return now_; }
  const Map& map() const { return map_; }
  const WallGrid& walls() const { return grid_; }
  const WorldOptions& options() const { return options_; }

  // Throws std::invalid_argument for an invalid config (including a base so fast that it
  // could cross its own radius in one tick); refuses a duplicate id or a start pose that
  // overlaps a wall or another body.
  Outcome addRobot(RobotConfig config);
  Outcome removeRobot(std::string_view id);
  // The robot follows this velocity until a newer command or the command timeout.
  Outcome command(std::string_view id, const Twist& twist);
  // Kills the robot's process: its body stays, commands are refused and the base's watchdog
  // brings it to rest. Its sensors keep producing, as hardware would.
  Outcome stopRobot(std::string_view id);
  Outcome restartRobot(std::string_view id);

  Outcome addPerson(PersonConfig config);
  Outcome removePerson(std::string_view id);
  // Walks along a route to the place (by id, name or alias).
  Outcome walkTo(std::string_view person, std::string_view place);
  // Walks to in_front_distance ahead of the robot on its path (along its velocity, or its
  // heading when still) and stands there, facing it, until told otherwise.
  Outcome stepInFront(std::string_view person, std::string_view robot);
  Outcome stand(std::string_view person);
  // Walks to the place, or without one back to where stepInFront found them.
  Outcome leave(std::string_view person, std::optional<std::string_view> place = std::nullopt);

  // Advances the world by dt_ms (>= 0) and returns what became due on the way.
  StepOutput step(TimeMs dt_ms);

  std::vector<RobotState> robots() const;  // ground truth, evaluation only
  std::optional<RobotState> robot(std::string_view id) const;
  std::vector<PersonState> people() const;

 private:
  struct Robot {
    Robot(RobotConfig config, std::uint64_t odometry_seed, std::uint64_t laser_seed);
    RobotConfig config;
    Pose2 pose;
    Twist twist;
    Twist command;
    TimeMs command_at = 0;
    bool has_command = false;
    bool running = true;
    bool bumped = false;
    OdometryIntegrator odometry;
    std::mt19937_64 laser_rng;
    TimeMs next_scan = 0;
    TimeMs next_odometry = 0;
  };
  struct Person {
    Person(PersonConfig config, std::uint64_t seed);
    PersonConfig config;
    Pose2 pose;
    Activity activity = Activity::Standing;
    std::vector<Vec2> route;
    std::size_t route_next = 0;
    std::string robot;     // Approaching / InFront: whose path
    Vec2 return_to{0, 0};  // where stepInFront found them
    TimeMs idle_since = 0;
    std::mt19937_64 rng;
  };

  Robot* findRobot(std::string_view id);
  const Robot* findRobot(std::string_view id) const;
  Person* findPerson(std::string_view id);
  bool overlapsAnything(const Vec2& p, double radius) const;
  Outcome startRoute(Person& person, const Vec2& goal, Activity activity);
  // The nearest point to p the router takes as an end, reached from p in a straight step
  // through no wall; p itself when it is taken.
  std::optional<Vec2> routableNear(const Vec2& p) const;
  void advance(double dt);
  void movePerson(Person& person, double dt);
  void moveRobot(Robot& robot, double dt);
  bool blocked(const Robot& robot, const Vec2& to) const;
  bool commandInForce(const Robot& robot) const;
  Outcome setRunning(std::string_view id, bool running);
  Vec2 spotAhead(const Robot& robot, double person_radius) const;
  void emitDue(StepOutput& out);
  PersonState stateOf(const Person& person) const;
  RobotState stateOf(const Robot& robot) const;
  TimeMs firstDue(double rate_hz) const;

  Map map_;
  WorldOptions options_;
  Router router_;
  WallGrid grid_;
  TimeMs now_ = 0;
  TimeMs next_ground_truth_ = 0;
  TimeMs next_people_ = 0;
  std::vector<Robot> robots_;
  std::vector<Person> people_;
};

// The period in whole milliseconds of a rate in Hz (at least 1 ms).
TimeMs periodMs(double rate_hz);

}  // namespace cobot::sim
