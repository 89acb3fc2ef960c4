// cobot-sim: the fleet simulator. Flags -> options -> map, world, scenario -> DDS node ->
// the simulation on its own thread until the duration, the scenario's end or a signal.
// SIGUSR1 writes the picture now.
#include "common/dds/node.h"
#include "common/dds/options.h"
#include "common/log.h"
#include "common/map.h"
#include "common/travel_oracle.h"
#include "sim/dds/sim_node.h"
#include "sim/dds/simulation.h"
#include "sim/processes/robot_processes.h"
#include "sim/scenario/executor.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>

namespace {

std::atomic<bool> g_stop{false};
std::atomic<bool> g_picture{false};

void onStop(int) { g_stop = true; }
void onPicture(int) { g_picture = true; }

cobot::TimeMs seconds(double s) { return static_cast<cobot::TimeMs>(std::llround(s * 1000.0)); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cobot-sim: the fleet simulator. Publishes the fleet clock and, per robot, odometry and laser "
      "scans; applies velocity commands; simulates passers-by; runs scenario files."};
  cobot::dds::DdsOptions dds;
  cobot::dds::addDdsOptions(app, dds, "sim");
  std::string map_file, scenario_file, picture, start_time = "now", spawn, log_level = "info";
  std::vector<std::string> robots, robot_args, told_starts;
  std::optional<std::uint64_t> seed;
  double rate = 1.0, picture_every = 0.0, wait_s = 30.0;
  std::optional<double> duration;
  app.add_option("--map", map_file, "building map (default: the shipped office floor)")->check(CLI::ExistingFile);
  app.add_option("--robot", robots, "a robot id and start place, ID@PLACE (repeat)")->required();
  app.add_option("--seed", seed, "random seed of the world (default: the scenario's, else 1)");
  app.add_option("--rate", rate, "sim seconds per wall second; 0: as fast as possible")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--scenario", scenario_file, "scenario file (sim/scenarios/README.md); exit 1 if an expectation fails")
      ->check(CLI::ExistingFile);
  app.add_option("--picture", picture, "write an SVG picture of the world here at the end (and on SIGUSR1)");
  app.add_option("--picture-every", picture_every, "also write the picture every this many sim seconds")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", duration, "stop after this many sim seconds (default: the scenario's end, else never)")
      ->check(CLI::PositiveNumber);
  app.add_option("--start-time", start_time, "fleet time of the simulation's start: ISO 8601 or 'now'")
      ->capture_default_str();
  app.add_option("--spawn-robots", spawn, "start one robot process per robot with this cobot-robot executable")
      ->check(CLI::ExistingFile);
  app.add_option("--robot-arg", robot_args, "an extra argument for every spawned robot process (repeat)");
  app.add_option("--tell-start", told_starts,
                 "ID@PLACE: the spawned robot ID is told it starts at PLACE, not where it is (a wrong start in a "
                 "fleet file; repeat)");
  app.add_option("--wait", wait_s,
                 "with a scenario or spawned robots: wall seconds to wait for the server and "
                 "the robots before the clock starts")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  bool free_running = false;
  app.add_flag("--free-running", free_running,
               "keep the clock's rate whatever the robots do (default: the clock waits for every robot's control "
               "tick, so a run does not depend on the machine's load)");
  std::string user, password_file;
  app.add_option("--user", user, "the account the scenario books as (an administrator books for its owners)")
      ->envname("COBOT_USER");
  app.add_option("--password-file", password_file, "that account's password: this file's first line")
      ->envname("COBOT_PASSWORD_FILE")
      ->check(CLI::ExistingFile);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    cobot::log::init("cobot-sim", log_level);
    auto loaded = cobot::loadMap(map_file.empty() ? cobot::defaultMapPath() : std::filesystem::path(map_file));
    if (auto* error = std::get_if<cobot::MapError>(&loaded)) {
      std::cerr << "cobot-sim: " << error->message() << "\n";
      return 2;
    }
    const cobot::Map& map = std::get<cobot::Map>(loaded);

    std::optional<cobot::sim::Scenario> scenario;
    if (!scenario_file.empty()) {
      auto parsed = cobot::sim::loadScenario(scenario_file);
      if (auto* error = std::get_if<cobot::sim::ScenarioError>(&parsed)) {
        std::cerr << "cobot-sim: " << error->message() << "\n";
        return 2;
      }
      scenario = std::get<cobot::sim::Scenario>(std::move(parsed));
      const auto errors = cobot::sim::checkPlaces(*scenario, map, scenario_file);
      for (const auto& e : errors) std::cerr << "cobot-sim: " << e.message() << "\n";
      if (!errors.empty()) return 2;
    }

    const auto epoch = cobot::parseTime(start_time, cobot::SystemClock().now());
    if (!epoch) {
      std::cerr << "cobot-sim: --start-time: cannot read '" << start_time << "'\n";
      return 2;
    }

    // People walk the corridors along the travel oracle's routes.
    const cobot::TravelOracle oracle(map, {.clearance = 0.3});
    cobot::sim::WorldOptions world_options;
    world_options.seed = seed.value_or(scenario && scenario->seed ? *scenario->seed : 1);
    cobot::sim::World world(map, world_options,
                            [&](const cobot::Vec2& a, const cobot::Vec2& b) { return oracle.path(a, b); });

    std::vector<std::pair<std::string, std::string>> fleet;  // id, start place
    for (const auto& r : robots) {
      const auto robot = cobot::parseRobotAt(r);
      if (!robot) {
        std::cerr << "cobot-sim: --robot wants ID@PLACE, got '" << r << "'\n";
        return 2;
      }
      const std::string& id = robot->robot;
      const cobot::Place* place = map.findPlace(robot->place);
      if (!place) {
        std::cerr << "cobot-sim: --robot " << r << ": unknown place '" << robot->place << "'\n";
        return 2;
      }
      cobot::sim::RobotConfig config;
      config.id = id;
      config.start = place->pose;
      if (auto refusal = world.addRobot(config)) {
        std::cerr << "cobot-sim: --robot " << r << ": " << refusal->reason << "\n";
        return 2;
      }
      fleet.emplace_back(id, place->id);
    }

    std::map<std::string, std::string> told;  // id -> the start place its process is told
    for (const auto& t : told_starts) {
      const auto robot = cobot::parseRobotAt(t);
      const cobot::Place* place = robot ? map.findPlace(robot->place) : nullptr;
      const bool known =
          robot && std::any_of(fleet.begin(), fleet.end(), [&](const auto& f) { return f.first == robot->robot; });
      if (!place || !known) {
        std::cerr << "cobot-sim: --tell-start wants ID@PLACE with a robot of --robot and a place on the map, got '" << t
                  << "'\n";
        return 2;
      }
      told[robot->robot] = place->id;
    }

    std::unique_ptr<cobot::sim::ScenarioExecutor> executor;
    if (scenario) {
      executor = std::make_unique<cobot::sim::ScenarioExecutor>(*scenario, map, *epoch);
      executor->populate(world);
    }

    std::vector<std::string> robot_ids;
    for (const auto& [id, place] : fleet) robot_ids.push_back(id);
    cobot::sim::SimNode node(dds, robot_ids);
    if (!user.empty()) {
      std::ifstream in(password_file);
      std::string password;
      if (!std::getline(in, password) || password.empty()) {
        std::cerr << "cobot-sim: --user " << user << " needs --password-file with the password on its first line\n";
        return 2;
      }
      node.signInAs(user, password);
    }
    std::unique_ptr<cobot::sim::RobotProcesses> processes;
    if (!spawn.empty()) {
      processes = std::make_unique<cobot::sim::RobotProcesses>(spawn);
      for (const auto& [id, place] : fleet) {
        std::vector<std::string> args{
            "--id",      id,          "--sim-clock", "--domain",       std::to_string(dds.domain),
            "--profile", dds.profile, "--profiles",  dds.profiles_file};
        // On a secure profile each robot runs as its own identity from the same keys folder.
        if (!dds.keys_dir.empty()) args.insert(args.end(), {"--keys", dds.keys_dir});
        if (!map_file.empty()) args.insert(args.end(), {"--map", map_file});
        args.insert(args.end(), robot_args.begin(), robot_args.end());
        processes->add(id, std::move(args));
      }
    }

    cobot::sim::SimulationOptions options;
    options.epoch = *epoch;
    options.rate = rate;
    options.lockstep = !free_running;
    if (duration) options.duration = seconds(*duration);
    options.picture = picture;
    options.picture_every_ms = seconds(picture_every);
    if (executor || processes) options.wait_fleet = std::chrono::milliseconds(seconds(wait_s));
    if (scenario)
      for (const auto& a : scenario->actions)
        if (std::holds_alternative<cobot::sim::BookTask>(a.action)) options.wait_for_server = true;
    if (processes || scenario)
      for (const auto& [id, place] : fleet) options.wait_for_robots.push_back(id);
    cobot::sim::Simulation simulation(world, node, options, executor.get(), processes.get());

    std::signal(SIGINT, onStop);
    std::signal(SIGTERM, onStop);
    std::signal(SIGUSR1, onPicture);
    if (processes)
      for (const auto& [id, place] : fleet) processes->start(id, {"--start", told.contains(id) ? told[id] : place});
    cobot::log::info("cobot-sim on domain {} (profile {}): map '{}', {} robots, seed {}, rate {}", dds.domain,
                     dds.profile, map.name(), fleet.size(), world_options.seed, rate);

    int code = 0;
    std::thread stepper([&] { code = simulation.run(g_stop, g_picture); });
    stepper.join();
    if (processes) processes->stopAll();
    return code;
  } catch (const std::exception& e) {
    std::cerr << "cobot-sim: " << e.what() << "\n";
    return 1;
  }
}
