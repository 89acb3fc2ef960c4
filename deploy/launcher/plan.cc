#include "deploy/launcher/plan.h"

#include <sstream>

namespace cobot::deploy {

namespace {

void addDds(std::vector<std::string>& argv, const FleetDds& dds) {
  argv.insert(argv.end(), {"--domain", std::to_string(dds.domain), "--profile", dds.profile});
  if (!dds.profiles_file.empty()) argv.insert(argv.end(), {"--profiles", dds.profiles_file.string()});
  if (!dds.keys.empty()) argv.insert(argv.end(), {"--keys", dds.keys.string()});
}

std::string formatRate(double rate) {
  std::ostringstream out;
  out << rate;
  return out.str();
}

}  // namespace

std::vector<ProcessSpec> planFleet(const Fleet& fleet, const Binaries& binaries) {
  const FleetPaths paths(fleet.data_dir);
  std::vector<ProcessSpec> specs;
  std::vector<std::string> before;  // what every later process waits for

  if (const auto& ds = fleet.dds.discovery_server) {
    ProcessSpec discovery{
        .name = "discovery", .argv = {(binaries.dir / "cobot-discovery").string()}, .readiness = Readiness::Started};
    addDds(discovery.argv,
           {.domain = fleet.dds.domain, .profile = ds->profile, .profiles_file = fleet.dds.profiles_file});
    specs.push_back(std::move(discovery));
    before.push_back("discovery");
  }

  // The simulator comes first: its clock is the fleet's time, which the server waits for.
  if (const auto& sim = fleet.sim) {
    ProcessSpec s{.name = "sim",
                  .argv = {(binaries.dir / "cobot-sim").string(), "--map", fleet.map.string()},
                  .after = before,
                  .readiness = Readiness::SimClock};
    for (const auto& r : fleet.robots) s.argv.insert(s.argv.end(), {"--robot", r.id + "@" + r.start});
    s.argv.insert(s.argv.end(), {"--rate", formatRate(sim->rate)});
    if (sim->seed) s.argv.insert(s.argv.end(), {"--seed", std::to_string(*sim->seed)});
    if (!sim->scenario.empty()) s.argv.insert(s.argv.end(), {"--scenario", sim->scenario.string()});
    if (!sim->picture.empty()) s.argv.insert(s.argv.end(), {"--picture", sim->picture.string()});
    if (!sim->user.empty())
      s.argv.insert(s.argv.end(), {"--user", sim->user, "--password-file", sim->password_file.string()});
    addDds(s.argv, fleet.dds);
    specs.push_back(std::move(s));
    before.push_back("sim");
  }

  ProcessSpec server{.name = "server",
                     .argv = {(binaries.dir / "cobot-server").string()},
                     .after = before,
                     .readiness = Readiness::ServerPing};
  auto& a = server.argv;
  a.insert(a.end(), {"--data-dir", paths.serverDir().string(), "--map", fleet.map.string()});
  if (!fleet.server.config.empty()) a.insert(a.end(), {"--config", fleet.server.config.string()});
  if (!fleet.server.users.empty()) a.insert(a.end(), {"--users", fleet.server.users.string()});
  if (!fleet.server.smtp.empty()) a.insert(a.end(), {"--smtp", fleet.server.smtp});
  for (const auto& r : fleet.robots) a.insert(a.end(), {"--robot", r.id + "@" + r.start});
  if (fleet.sim) a.push_back("--sim-clock");
  a.insert(a.end(), {"--log-level", fleet.server.log_level});
  addDds(a, fleet.dds);
  specs.push_back(std::move(server));
  before.push_back("server");

  for (const auto& r : fleet.robots) {
    ProcessSpec robot{.name = r.id,
                      .argv = {(binaries.dir / "cobot-robot").string(), "--id", r.id, "--start", r.start, "--map",
                               fleet.map.string(), "--data-dir", paths.robotDir(r.id).string()},
                      .after = before,
                      .readiness = Readiness::RobotStatus,
                      .robot_id = r.id};
    if (fleet.sim) robot.argv.push_back("--sim-clock");
    addDds(robot.argv, fleet.dds);
    specs.push_back(std::move(robot));
  }

  if (const auto& web = fleet.web) {
    ProcessSpec w{.name = "web",
                  .argv = {(binaries.dir / "cobot-web").string(), "--listen", web->listen, "--port",
                           std::to_string(web->port), "--map", fleet.map.string()},
                  .after = {"server"},
                  .readiness = Readiness::Started};
    if (!web->cert.empty()) w.argv.insert(w.argv.end(), {"--cert", web->cert.string(), "--key", web->key.string()});
    addDds(w.argv, fleet.dds);
    specs.push_back(std::move(w));
  }

  for (auto& spec : specs) spec.log_file = paths.logFile(spec.name);
  return specs;
}

std::vector<std::pair<std::string, std::string>> fleetEnvironment(const Fleet& fleet) {
  if (!fleet.dds.discovery_server) return {};
  return {{"ROS_DISCOVERY_SERVER", fleet.dds.discovery_server->address}};
}

std::string commandLine(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& arg : argv) {
    if (!out.empty()) out += ' ';
    const bool plain = !arg.empty() && arg.find_first_not_of(
                                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                           "0123456789-_./@:=+,") == std::string::npos;
    if (plain) {
      out += arg;
      continue;
    }
    out += '\'';
    for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

}  // namespace cobot::deploy
