// cobot-server: the fleet's scheduling agent. Flags -> options -> map, oracle, task database
// (users seeded from the users file) -> BookingService and AccountService cores behind the
// RequestGate -> DDS node -> run until SIGINT/SIGTERM.
#include "common/dds/clock_follower.h"
#include "common/dds/node.h"
#include "common/dds/options.h"
#include "common/log.h"
#include "common/map.h"
#include "common/travel_oracle.h"
#include "server/accounts/account_service.h"
#include "server/accounts/request_gate.h"
#include "server/accounts/secrets.h"
#include "server/booking/booking_service.h"
#include "server/config.h"
#include "server/dds/server_node.h"
#include "server/notify/dispatcher.h"
#include "server/notify/mailer.h"
#include "server/store/task_store.h"
#include "server/store/users_file.h"

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <iostream>
#include <thread>

namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) { g_stop = true; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cobot-server: books and schedules the fleet's tasks, pushes each robot its schedule, "
      "authorizes cancels and sends notices."};
  cobot::dds::DdsOptions dds;
  cobot::dds::addDdsOptions(app, dds, "server");
  std::string config_file, data_dir, map_file, users_file, smtp_url, log_level = "info";
  std::vector<std::string> robots;
  bool sim_clock = false;
  app.add_option("--config", config_file, "server configuration (YAML, a `server:` section)")->check(CLI::ExistingFile);
  app.add_option("--data-dir", data_dir,
                 "folder for the task database, notice spool and logs (default: " +
                     cobot::server::defaultDataDir().string() + ")");
  app.add_option("--map", map_file, "building map (default: the shipped office floor)");
  app.add_option("--users", users_file, "users file (YAML) to seed the database with");
  app.add_option("--robot", robots, "a robot id and start place, ID@PLACE (repeat); adds to the config's robots");
  app.add_option("--smtp", smtp_url, "SMTP server URL for notices (smtp://host:port); default: spool .eml files");
  app.add_flag("--sim-clock", sim_clock, "follow the simulator's clock topic instead of wall time");
  double lost_grace_s = -1;
  app.add_option("--robot-lost-grace", lost_grace_s,
                 "seconds (fleet time) a silent robot keeps its tasks before they are re-planned (default 15)")
      ->check(CLI::NonNegativeNumber);
  std::string dialog_cancel;
  app.add_option("--dialog-cancel", dialog_cancel,
                 "what a passer-by gives a robot's dialog to cancel its task: name (the owner's or an "
                 "administrator's), pin (the PIN they set with `cobotctl users pin`) or off (default: name)")
      ->check(CLI::IsMember({"name", "pin", "off"}));
  double token_hours = -1;
  app.add_option("--token-hours", token_hours, "how long a sign-in token lasts, hours of fleet time (default 12)")
      ->check(CLI::PositiveNumber);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    auto config = cobot::server::loadServerConfig(
        config_file.empty() ? std::nullopt : std::optional<std::filesystem::path>(config_file));
    if (!data_dir.empty()) config.data_dir = data_dir;
    if (!map_file.empty()) config.map_file = map_file;
    if (!users_file.empty()) config.users_file = users_file;
    if (!smtp_url.empty()) config.notify.smtp.url = smtp_url;
    if (sim_clock) config.sim_clock = true;
    if (!dialog_cancel.empty())
      config.accounts.dialog_cancel = *cobot::accounts::parseDialogCancelPolicy(dialog_cancel);
    if (token_hours > 0) config.accounts.token_lifetime = static_cast<cobot::TimeMs>(token_hours * cobot::kHourMs);
    if (lost_grace_s >= 0) config.service.robot_lost_grace = static_cast<cobot::TimeMs>(lost_grace_s * 1000);
    if (config.notify.spool_dir.is_relative()) config.notify.spool_dir = config.data_dir / config.notify.spool_dir;
    for (const auto& r : robots) {
      const auto robot = cobot::parseRobotAt(r);
      if (!robot) {
        std::cerr << "cobot-server: --robot wants ID@PLACE, got '" << r << "'\n";
        return 2;
      }
      config.robots.push_back({robot->robot, robot->place, std::nullopt});
    }
    std::filesystem::create_directories(config.data_dir);
    cobot::log::init("cobot-server", log_level, config.data_dir / "logs" / "cobot-server.log");

    auto loaded = cobot::loadMap(config.map_file);
    if (auto* error = std::get_if<cobot::MapError>(&loaded)) {
      std::cerr << "cobot-server: " << error->message() << "\n";
      return 2;
    }
    const auto& map = std::get<cobot::Map>(loaded);
    cobot::TravelOracle oracle(map, config.travel);
    auto store = cobot::store::TaskStore::open(config.data_dir / "tasks.sqlite");
    if (!config.users_file.empty())
      cobot::store::seedUsers(store, config.users_file,
                              [](std::string_view p) { return cobot::accounts::hashSecret(p); });

    cobot::server::BookingService service(oracle, store, cobot::server::initialRobots(config, map), config.service);
    cobot::store::AccountStore account_store(store);
    cobot::accounts::AccountService accounts(account_store, config.accounts);
    cobot::accounts::RequestGate gate(service, accounts);
    auto transport = cobot::notify::makeTransport(config.notify);
    cobot::notify::NoticeDispatcher dispatcher(store, *transport, config.notify.from, config.notify.retry,
                                               config.notify.max_per_round);

    cobot::SystemClock wall;
    cobot::SimClock sim;
    std::unique_ptr<cobot::dds::Node> clock_node;
    std::unique_ptr<cobot::dds::ClockFollower> follower;
    const cobot::Clock* clock = &wall;
    if (config.sim_clock) {
      clock_node = std::make_unique<cobot::dds::Node>(dds, "cobot-server-clock");
      follower = std::make_unique<cobot::dds::ClockFollower>(*clock_node, sim);
      follower->waitForClockUnless(g_stop);
      clock = &sim;
    }

    service.restore(clock->now());
    cobot::server::ServerNode node(dds, gate, *clock);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);

    // Notices leave on their own thread: a slow or dead mail server never delays a booking, and
    // a fault there (a store error) is caught and retried later (server/notify/mailer.h).
    cobot::notify::Mailer mail_loop(dispatcher, store);
    std::thread mailer([&] { mail_loop.run(*clock, g_stop); });
    cobot::log::info(
        "cobot-server '{}' ready on domain {} (profile {}), map '{}' with {} places, {} robots, data in {}, "
        "cancel by dialog: {}",
        config.service.server_name, dds.domain, dds.profile, map.name(), map.places().size(), config.robots.size(),
        config.data_dir.string(), toString(config.accounts.dialog_cancel));
    node.run(g_stop);
    mailer.join();
    cobot::log::info("cobot-server stopped");
  } catch (const std::exception& e) {
    std::cerr << "cobot-server: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
