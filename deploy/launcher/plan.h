// From a fleet file to the processes that run it: each one's command line, what it waits for
// before it starts, how the launcher knows it is ready, and where its log goes. Pure: nothing
// is started here.
#pragma once

#include "deploy/launcher/fleet.h"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace cobot::deploy {

enum class Readiness {
  Started,      // ready once running (cobot-discovery)
  ServerPing,   // cobot-server answers a Ping query
  SimClock,     // the simulator publishes its clock
  RobotStatus,  // the robot publishes its RobotStatus
};

struct ProcessSpec {
  std::string name;                // "discovery", "server", "sim", or a robot id
  std::vector<std::string> argv;   // argv[0] is the executable
  std::vector<std::string> after;  // processes that must be ready before this one starts
  Readiness readiness = Readiness::Started;
  std::string robot_id;  // for Readiness::RobotStatus
  std::filesystem::path log_file;
};

struct Binaries {
  std::filesystem::path dir;  // cobot-discovery, cobot-server, cobot-sim, cobot-robot
};

// Where the launcher keeps its files in a fleet's data dir.
struct FleetPaths {
  explicit FleetPaths(const std::filesystem::path& data_dir) : data_dir(data_dir) {}
  std::filesystem::path data_dir;
  std::filesystem::path pidFile() const { return data_dir / "launcher.pid"; }
  std::filesystem::path stateFile() const { return data_dir / "launcher.json"; }
  std::filesystem::path logDir() const { return data_dir / "logs"; }
  std::filesystem::path logFile(const std::string& process) const { return logDir() / (process + ".log"); }
  std::filesystem::path serverDir() const { return data_dir / "server"; }
  std::filesystem::path robotDir(const std::string& id) const { return data_dir / "robots" / id; }
};

// Discovery server, simulator, server, then the robots; each waits for the ones before.
std::vector<ProcessSpec> planFleet(const Fleet& fleet, const Binaries& binaries);

// The environment every process of the fleet (and the launcher's own probes) runs with.
std::vector<std::pair<std::string, std::string>> fleetEnvironment(const Fleet& fleet);

// "cobot-server --data-dir ... --domain 7" with arguments quoted where the shell needs it.
std::string commandLine(const std::vector<std::string>& argv);

}  // namespace cobot::deploy
