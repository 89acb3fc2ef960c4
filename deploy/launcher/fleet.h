// A fleet file: everything `cobot-launch` needs to bring one fleet up on one machine (the map,
// the server's settings, the robots, the simulator, the DDS profile and domain, and how crashed
// processes are restarted). The format is documented in deploy/fleet/README.md; unknown keys
// are errors that name the file, the line and the key.
#pragma once

#include "common/time.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cobot::deploy {

struct FleetRobot {
  std::string id;     // also the process name and its log prefix
  std::string start;  // a place of the map (id, name or alias)
};

struct FleetServer {
  std::filesystem::path config;  // optional cobot-server config file (a `server:` section)
  std::filesystem::path users;   // optional users file seeded into the database
  std::string smtp;              // optional SMTP URL; empty: notices are spooled as .eml files
  std::string log_level = "info";
};

struct FleetSim {
  double rate = 1.0;  // sim seconds per wall second; 0: as fast as possible
  std::optional<std::uint64_t> seed;
  std::filesystem::path scenario;  // optional scenario file
  std::filesystem::path picture;   // optional SVG picture of the world written by the sim
  std::string user;                // the account the scenario books as (with password_file)
  std::filesystem::path password_file;
};

// The website (cobot-web), started after the server: loopback only unless `listen` says otherwise.
struct FleetWeb {
  std::string listen = "127.0.0.1";
  int port = 8080;
  std::filesystem::path cert, key;  // both: HTTPS
};

// A Fast DDS discovery server (cobot-discovery) the launcher starts before everything else.
// Every process gets ROS_DISCOVERY_SERVER=address, which turns a simple-discovery profile
// (loopback, udp) into a client of it; the discovery_client profile names the same address.
struct DiscoveryServer {
  std::string profile = "discovery_server";  // the server's participant profile
  std::string address = "127.0.0.1:11811";   // where that profile listens
};

struct FleetDds {
  int domain = 0;
  std::string profile = "loopback";
  std::filesystem::path profiles_file;  // empty: the installed deploy/dds/profiles.xml
  // The fleet's keys (deploy/cobot-keys) for the secure profiles; every process runs as its
  // own identity in it (server, sim, each robot's id; the launcher's probes as "launcher").
  std::filesystem::path keys;
  std::optional<DiscoveryServer> discovery_server;
};

// How the supervisor restarts and stops processes; times in milliseconds.
struct RestartOptions {
  enum class Policy { Never, OnFailure, Always };
  Policy policy = Policy::OnFailure;
  TimeMs backoff_initial = 500;  // first restart delay, doubled after each further crash
  TimeMs backoff_max = 30'000;
  TimeMs stable_after = 10'000;   // a process up this long has its back-off reset
  TimeMs ready_timeout = 60'000;  // not ready by then: stopped and restarted
  TimeMs stop_grace = 5'000;      // SIGTERM, then SIGKILL after this
};

struct Fleet {
  std::string name;
  std::filesystem::path source;    // the fleet file
  std::filesystem::path map;       // every process loads the same map
  std::filesystem::path data_dir;  // launcher state, logs, the server's and robots' data
  FleetDds dds;
  FleetServer server;
  std::optional<FleetSim> sim;  // absent: no simulator, processes run on wall time
  std::vector<FleetRobot> robots;
  std::optional<FleetWeb> web;  // absent: no website
  RestartOptions restart;
};

// What the fleet file may leave out and the launcher knows from its environment.
struct FleetDefaults {
  int domain = 0;                   // $COBOT_DOMAIN, else 0
  std::filesystem::path data_root;  // data_dir defaults to data_root / "fleets" / name
  std::filesystem::path map;        // the shipped office floor
};

// Relative paths in the file are taken from the file's folder. Checks the robots' start places
// on the map. Throws ConfigError naming the file, the line and the key.
Fleet loadFleet(const std::filesystem::path& file, const FleetDefaults& defaults);
Fleet parseFleet(const std::string& yaml, const std::string& source, const std::filesystem::path& base_dir,
                 const FleetDefaults& defaults);

}  // namespace cobot::deploy
