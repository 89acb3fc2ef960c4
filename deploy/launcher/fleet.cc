#include "deploy/launcher/fleet.h"

#include "common/config.h"
#include "common/dds/options.h"
#include "common/map.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace cobot::deploy {

namespace {

namespace fs = std::filesystem;

// Names become process names, log file names and log prefixes: keep them to a safe alphabet.
bool isName(const std::string& s) {
  return !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
  });
}

fs::path pathFrom(const ConfigNode& node, const std::string& key, const fs::path& base) {
  const auto text = node.get<std::string>(key, "");
  if (text.empty()) return {};
  const fs::path p(text);
  return p.is_absolute() ? p : (base / p).lexically_normal();
}

TimeMs positiveMs(const ConfigNode& node, const std::string& key, TimeMs fallback) {
  const auto v = node.get<TimeMs>(key, fallback);
  if (v <= 0) throw ConfigError(node.where(key) + ": '" + key + "' must be positive");
  return v;
}

FleetDds readDds(const ConfigNode& d, const fs::path& base, const FleetDefaults& defaults) {
  FleetDds dds;
  dds.domain = d.get("domain", defaults.domain);
  if (dds.domain < 0 || dds.domain > 232) throw ConfigError(d.where("domain") + ": domain must be 0..232");
  dds.profiles_file = pathFrom(d, "profiles", base);
  dds.profile = d.get<std::string>("profile", dds.profile);
  if (dds.profiles_file.empty() && !dds::isShippedProfile(dds.profile))
    throw ConfigError(d.where("profile") + ": unknown profile '" + dds.profile + "' (" + dds::shippedProfileList() +
                      "; or give a `profiles` file)");
  dds.keys = pathFrom(d, "keys", base);
  if (dds.profile.starts_with("secure") && dds.keys.empty())
    throw ConfigError(d.where("profile") + ": profile '" + dds.profile +
                      "' needs `keys:` (a folder made by deploy/cobot-keys)");
  // The shipped client profile needs a server; it is started here unless the file says where.
  if (d.has("discovery_server") || dds.profile == "discovery_client") {
    const ConfigNode s = d.child("discovery_server");
    DiscoveryServer server;
    server.profile = s.get("profile", server.profile);
    server.address = s.get("address", server.address);
    const auto colon = server.address.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == server.address.size())
      throw ConfigError(s.where("address") + ": address must be HOST:PORT, got '" + server.address + "'");
    dds.discovery_server = server;
  }
  return dds;
}

RestartOptions readRestart(const ConfigNode& r) {
  RestartOptions o;
  const auto policy = r.get<std::string>("policy", "on-failure");
  if (policy == "no")
    o.policy = RestartOptions::Policy::Never;
  else if (policy == "on-failure")
    o.policy = RestartOptions::Policy::OnFailure;
  else if (policy == "always")
    o.policy = RestartOptions::Policy::Always;
  else
    throw ConfigError(r.where("policy") + ": unknown restart policy '" + policy + "' (no, on-failure, always)");
  o.backoff_initial = positiveMs(r, "backoff_initial_ms", o.backoff_initial);
  o.backoff_max = positiveMs(r, "backoff_max_ms", o.backoff_max);
  if (o.backoff_max < o.backoff_initial)
    throw ConfigError(r.where("backoff_max_ms") + ": backoff_max_ms must be at least backoff_initial_ms");
  o.stable_after = positiveMs(r, "stable_after_ms", o.stable_after);
  o.ready_timeout = positiveMs(r, "ready_timeout_ms", o.ready_timeout);
  o.stop_grace = positiveMs(r, "stop_grace_ms", o.stop_grace);
  return o;
}

}  // namespace

Fleet parseFleet(const std::string& yaml, const std::string& source, const fs::path& base_dir,
                 const FleetDefaults& defaults) {
  const ConfigNode root = ConfigNode::parse(yaml, source);
  Fleet fleet;
  fleet.source = source;
  fleet.name = root.get<std::string>("name", fs::path(source).stem().string());
  if (!isName(fleet.name))
    throw ConfigError(root.where("name") + ": fleet name '" + fleet.name + "' must be 1..64 of A-Z a-z 0-9 - _");
  fleet.map = pathFrom(root, "map", base_dir);
  if (fleet.map.empty()) fleet.map = defaults.map;
  fleet.data_dir = pathFrom(root, "data_dir", base_dir);
  if (fleet.data_dir.empty()) fleet.data_dir = defaults.data_root / "fleets" / fleet.name;
  fleet.dds = readDds(root.child("dds"), base_dir, defaults);

  const ConfigNode server = root.child("server");
  fleet.server.config = pathFrom(server, "config", base_dir);
  fleet.server.users = pathFrom(server, "users", base_dir);
  fleet.server.smtp = server.get<std::string>("smtp", "");
  fleet.server.log_level = server.get("log_level", fleet.server.log_level);
  static const std::set<std::string> levels{"trace", "debug", "info", "warn", "error"};
  if (!levels.count(fleet.server.log_level))
    throw ConfigError(server.where("log_level") + ": unknown log level '" + fleet.server.log_level + "'");

  if (root.has("sim")) {
    const ConfigNode s = root.child("sim");
    FleetSim sim;
    sim.rate = s.get("rate", sim.rate);
    if (!(sim.rate >= 0) || !std::isfinite(sim.rate))
      throw ConfigError(s.where("rate") + ": rate must be 0 (as fast as possible) or more");
    if (s.has("seed")) sim.seed = s.get<std::uint64_t>("seed", 0);
    sim.scenario = pathFrom(s, "scenario", base_dir);
    sim.picture = pathFrom(s, "picture", base_dir);
    sim.user = s.get<std::string>("user", "");
    sim.password_file = pathFrom(s, "password_file", base_dir);
    if (sim.user.empty() != sim.password_file.empty())
      throw ConfigError(s.where(sim.user.empty() ? "password_file" : "user") +
                        ": the scenario's account needs both user and password_file");
    fleet.sim = sim;
  }

  if (root.has("web")) {
    const ConfigNode w = root.child("web");
    FleetWeb web;
    web.listen = w.get("listen", web.listen);
    web.port = w.get("port", web.port);
    if (web.port < 0 || web.port > 65535)
      throw ConfigError(w.where("port") + ": a TCP port is 0..65535 (0: any free one)");
    web.cert = pathFrom(w, "cert", base_dir);
    web.key = pathFrom(w, "key", base_dir);
    if (web.cert.empty() != web.key.empty())
      throw ConfigError(w.where(web.cert.empty() ? "key" : "cert") + ": HTTPS needs both cert and key");
    fleet.web = web;
  }

  // Start places are checked here so that a typo is one clear error, not a crash loop.
  const auto loaded = loadMap(fleet.map);
  if (const auto* error = std::get_if<MapError>(&loaded))
    throw ConfigError(root.where("map") + ": " + error->message());
  const Map& map = std::get<Map>(loaded);
  std::set<std::string> names{"server", "sim", "discovery", "web"};
  for (const auto& r : root.children("robots")) {
    FleetRobot robot;
    robot.id = r.require<std::string>("id");
    if (!isName(robot.id))
      throw ConfigError(r.where("id") + ": robot id '" + robot.id + "' must be 1..64 of A-Z a-z 0-9 - _");
    if (!names.insert(robot.id).second)
      throw ConfigError(r.where("id") + ": robot id '" + robot.id + "' is used twice (or is a process name)");
    robot.start = r.require<std::string>("start");
    if (!map.findPlace(robot.start))
      throw ConfigError(r.where("start") + ": unknown start place '" + robot.start + "' on map '" + map.name() + "'");
    fleet.robots.push_back(robot);
  }
  if (fleet.sim && fleet.robots.empty())
    throw ConfigError(root.where("sim") + ": a simulator needs robots to simulate (add `robots`)");
  fleet.restart = readRestart(root.child("restart"));
  root.finish();
  return fleet;
}

Fleet loadFleet(const fs::path& file, const FleetDefaults& defaults) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  return parseFleet(text.str(), file.string(), fs::absolute(file).parent_path(), defaults);
}

}  // namespace cobot::deploy
