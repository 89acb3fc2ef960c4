// cobot-server's configuration: where its data lives, the map and users it starts from, the
// robots of the fleet and where they start, travel and service times, the solver budgets, the
// accounts' settings (token lifetime, sign-in throttling, the dialog's cancel policy) and the
// email settings. Read from a YAML file whose unknown keys are errors; command-line flags
// override it.
#pragma once

#include "common/geometry.h"
#include "common/travel_oracle.h"
#include "server/accounts/account_service.h"
#include "server/booking/booking_service.h"
#include "server/notify/transport.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cobot::server {

struct RobotConfig {
  std::string id;
  std::string start_place;          // a place of the map, or
  std::optional<Pose2> start_pose;  // an explicit pose
};

struct ServerConfig {
  std::filesystem::path data_dir;  // database, spool, logs
  std::filesystem::path map_file;
  std::filesystem::path users_file;  // empty: none
  TravelOptions travel;
  std::vector<RobotConfig> robots;
  ServiceOptions service;
  accounts::AccountOptions accounts;
  notify::NotifyOptions notify;
  bool sim_clock = false;  // follow the simulator's clock topic
};

// $COBOT_DATA_DIR, else $XDG_DATA_HOME/cobot-fleet, else ~/.local/share/cobot-fleet.
std::filesystem::path defaultDataDir();

// Defaults, then the file's `server:` section (if `file` is given). Throws ConfigError.
// notify.spool_dir may stay relative: it is inside data_dir (resolve it after overriding data_dir).
ServerConfig loadServerConfig(const std::optional<std::filesystem::path>& file);

// The robots' starting states on `map`; throws ConfigError for an unknown start place.
std::vector<RobotState> initialRobots(const ServerConfig& config, const Map& map);

}  // namespace cobot::server
