#include "server/config.h"

#include "common/utf8.h"

#include <cmath>
#include <cstdlib>

namespace cobot::server {

std::filesystem::path defaultDataDir() {
  if (const char* dir = std::getenv("COBOT_DATA_DIR"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "cobot-fleet";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".local" / "share" / "cobot-fleet";
  return "cobot-fleet-data";
}

ServerConfig loadServerConfig(const std::optional<std::filesystem::path>& file) {
  ServerConfig config;
  config.data_dir = defaultDataDir();
  config.map_file = defaultMapPath();
  if (!file) return config;

  const ConfigNode root = ConfigNode::load(*file);
  const ConfigNode s = root.child("server");
  const auto relative = [&](const std::string& p) {
    std::filesystem::path path(p);
    return path.is_absolute() ? path : file->parent_path() / path;
  };
  if (s.has("data_dir")) config.data_dir = relative(s.get<std::string>("data_dir", ""));
  if (s.has("map")) config.map_file = relative(s.get<std::string>("map", ""));
  if (s.has("users")) config.users_file = relative(s.get<std::string>("users", ""));
  config.service.server_name = s.get("name", config.service.server_name);
  if (!isValidUtf8(config.service.server_name)) throw ConfigError(s.where("name") + ": name must be UTF-8");
  config.sim_clock = s.get("sim_clock", false);
  config.travel.clearance = s.get("clearance", config.travel.clearance);
  if (!(config.travel.clearance >= 0) || !std::isfinite(config.travel.clearance))
    throw ConfigError(s.where("clearance") + ": clearance must be a finite number of metres, 0 or more");
  config.travel.speed = s.get("speed", config.travel.speed);
  if (!(config.travel.speed > 0) || !std::isfinite(config.travel.speed))
    throw ConfigError(s.where("speed") + ": speed must be a finite positive number of m/s");
  config.service.booking_budget =
      std::chrono::milliseconds(s.atLeast<long>("booking_budget_ms", config.service.booking_budget.count(), 1));
  config.service.replan_budget =
      std::chrono::milliseconds(s.atLeast<long>("replan_budget_ms", config.service.replan_budget.count(), 1));
  config.service.robot_lost_grace = s.atLeast<TimeMs>("robot_lost_grace_ms", config.service.robot_lost_grace, 1);

  const ConfigNode service = s.child("service_times");
  auto& t = config.service.service_times;
  t.ask = service.get<TimeMs>("ask_ms", t.ask);
  t.load = service.get<TimeMs>("load_ms", t.load);
  t.unload = service.get<TimeMs>("unload_ms", t.unload);
  t.speak = service.get<TimeMs>("speak_ms", t.speak);
  t.telepresence = service.get<TimeMs>("telepresence_ms", t.telepresence);
  t.telepresence_fills_window = service.get("telepresence_fills_window", t.telepresence_fills_window);
  try {
    t.validate();
  } catch (const std::exception& e) {
    throw ConfigError(service.where() + ": " + e.what());
  }

  const ConfigNode accounts = s.child("accounts");
  auto& a = config.accounts;
  a.token_lifetime = static_cast<TimeMs>(
      accounts.get<double>("token_lifetime_h", static_cast<double>(a.token_lifetime) / kHourMs) * kHourMs);
  if (accounts.has("dialog_cancel")) {
    const auto text = accounts.get<std::string>("dialog_cancel", "");
    const auto policy = accounts::parseDialogCancelPolicy(text);
    if (!policy) throw ConfigError(accounts.where("dialog_cancel") + ": 'name', 'pin' or 'off', not '" + text + "'");
    a.dialog_cancel = *policy;
  }
  a.free_failures = accounts.get("login_free_failures", a.free_failures);
  a.backoff_initial = accounts.get<TimeMs>("login_backoff_ms", a.backoff_initial);
  a.backoff_max = accounts.get<TimeMs>("login_backoff_max_ms", a.backoff_max);
  a.global_failures = accounts.get("login_failures_per_window", a.global_failures);
  a.global_window = accounts.get<TimeMs>("login_window_ms", a.global_window);
  try {
    a.validate();
  } catch (const std::exception& e) {
    throw ConfigError(accounts.where() + ": " + e.what());
  }

  for (const auto& r : s.children("robots")) {
    RobotConfig robot;
    robot.id = r.require<std::string>("id");
    if (robot.id.empty() || robot.id.size() > 64 || !isValidUtf8(robot.id))
      throw ConfigError(r.where("id") + ": robot id must be 1..64 characters of UTF-8");
    robot.start_place = r.get<std::string>("start", "");
    if (r.has("pose")) {
      const auto pose = r.child("pose");
      robot.start_pose = Pose2{pose.require<double>("x"), pose.require<double>("y"), pose.get("theta", 0.0)};
      if (!std::isfinite(robot.start_pose->x) || !std::isfinite(robot.start_pose->y) ||
          !std::isfinite(robot.start_pose->theta))
        throw ConfigError(pose.where() + ": robot '" + robot.id + "' pose must be finite numbers");
    }
    if (robot.start_place.empty() && !robot.start_pose)
      throw ConfigError(r.where() + ": robot '" + robot.id + "' needs a start place or a pose");
    config.robots.push_back(robot);
  }
  // A relative spool_dir stays relative: it lives in the data folder, which --data-dir may still move.
  if (s.has("notify")) config.notify = notify::readNotifyOptions(s.child("notify"));
  root.finish();
  return config;
}

std::vector<RobotState> initialRobots(const ServerConfig& config, const Map& map) {
  std::vector<RobotState> robots;
  for (const auto& r : config.robots) {
    RobotState state;
    state.id = r.id;
    if (r.start_pose) {
      state.pose = *r.start_pose;
    } else {
      const Place* place = map.findPlace(r.start_place);
      if (!place)
        throw ConfigError("robot '" + r.id + "': unknown start place '" + r.start_place + "' on map '" + map.name() +
                          "'");
      state.pose = place->pose;
    }
    robots.push_back(state);
  }
  return robots;
}

}  // namespace cobot::server
