// The running simulator: steps the World at a fixed tick, paced at `rate` times real time,
// publishes the fleet clock and the sensor streams through a SimNode, applies velocity
// commands, carries out a scenario (when given one) and judges it, and draws pictures of the
// run (walls, places, robots with the trails they drove, people).
#pragma once

#include "common/time.h"
#include "sim/dds/sim_node.h"
#include "sim/processes/robot_processes.h"
#include "sim/scenario/executor.h"
#include "sim/world/lockstep.h"
#include "sim/world/world.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cobot::sim {

struct SimulationOptions {
  TimeMs epoch = 0;                // fleet time of sim time 0
  double rate = 1.0;               // sim seconds per wall second; 0: as fast as possible
  TimeMs clock_period_ms = 20;     // sim time between clock samples (a multiple of the tick)
  std::optional<TimeMs> duration;  // sim time; none: until stopped (or the scenario ends)
  std::filesystem::path picture;   // empty: no pictures
  TimeMs picture_every_ms = 0;     // sim time; 0: only at the end and on request
  // Before the clock starts (it is published paused meanwhile), wait up to this long of wall
  // time for the server (when `wait_for_server`) and for each of `wait_for_robots` to be up.
  std::chrono::milliseconds wait_fleet{0};
  bool wait_for_server = false;
  std::vector<std::string> wait_for_robots;
  std::chrono::milliseconds booking_timeout{10'000};
  // Lockstep (sim/world/lockstep.h): the clock waits for the robots' control loops, so that a
  // run does not depend on the machine's load. Off: the clock keeps its rate whatever the robots
  // do (the fleet benchmark measures whether they keep up).
  bool lockstep = true;
  TimeMs robot_tick_ms = 50;                           // cobot-robot's control period
  std::chrono::milliseconds lockstep_patience{5'000};  // wall time a silent robot is waited for

  // Throws std::invalid_argument naming the bad field (for a world with tick `tick_ms`).
  void validate(TimeMs tick_ms) const;
};

class Simulation {
 public:
  // `executor` and `processes` may be null (no scenario; robots not owned).
  Simulation(World& world, SimNode& node, SimulationOptions options, ScenarioExecutor* executor,
             RobotProcesses* processes);

  // Runs until `stop`, the duration, or the scenario's end. `picture_requested` is cleared
  // when a picture has been written for it. Returns the exit code: 0, or 1 when the scenario
  // had a failed expectation or an action that could not be carried out.
  int run(const std::atomic<bool>& stop, std::atomic<bool>& picture_requested);
  void writePicture() const;

 private:
  void waitForFleet(const std::atomic<bool>& stop);
  // Lockstep: returns once every robot that follows the clock ticked within a control period
  // of `fleet_time` (or was let go).
  void waitForRobots(TimeMs fleet_time, const std::atomic<bool>& stop);
  void record(const std::vector<GroundTruth>& poses);
  int report() const;

  World& world_;
  SimNode& node_;
  SimulationOptions options_;
  ScenarioExecutor* executor_;
  RobotProcesses* processes_;
  std::map<std::string, std::vector<Vec2>> trails_;
  Lockstep lockstep_;
};

}  // namespace cobot::sim
