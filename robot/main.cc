// cobot-robot: one robot (or several, `--id a,b,c`) of the fleet. Flags -> options -> map,
// travel oracle, planner, knowledge base -> DDS node, fleet client, clock -> one RobotNode per
// robot, fed by its own readers (RobotInputs) -> RobotRunner on the fleet clock (a control loop
// and a dialog thread) until SIGINT/SIGTERM. With --stats-every, each robot logs a
// self-measurement line (robot/core/self_measurement.h) for benchmarks/fleet.
#include "common/dds/clock_follower.h"
#include "common/dds/convert.h"
#include "common/dds/node.h"
#include "common/dds/options.h"
#include "common/dds/topics.h"
#include "common/log.h"
#include "common/map.h"
#include "common/travel_oracle.h"
#include "robot/core/robot_config_file.h"
#include "robot/core/robot_runner.h"
#include "robot/dds/robot_inputs.h"
#include "robot/dds/robot_node.h"
#include "robot/dialog/corpus.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <fstream>
#include <iostream>
#include <sstream>

namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) { g_stop = true; }

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, sep);)
    if (!part.empty()) out.push_back(part);
  return out;
}

std::optional<cobot::Pose2> parsePose(const std::string& text) {
  const auto parts = split(text, ',');
  if (parts.size() != 3) return std::nullopt;
  try {
    return cobot::Pose2{std::stod(parts[0]), std::stod(parts[1]), std::stod(parts[2])};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// One start pose per robot: from --pose (x,y,theta;...) or the places of --start (a,b,...);
// a single one is shared by all. A string says what is wrong.
std::variant<std::vector<cobot::Pose2>, std::string> startPoses(const cobot::Map& map, std::size_t robots,
                                                                const std::string& start, const std::string& pose) {
  std::vector<cobot::Pose2> poses;
  if (!start.empty() && !pose.empty()) return std::string("give --start or --pose, not both");
  if (start.empty() && pose.empty()) return std::string("give the robot's start: --start PLACE or --pose x,y,theta");
  for (const auto& s : split(pose, ';')) {
    auto p = parsePose(s);
    if (!p) return "--pose wants x,y,theta (radians), got '" + s + "'";
    poses.push_back(*p);
  }
  for (const auto& s : split(start, ',')) {
    const cobot::Place* place = map.findPlace(s);
    if (!place) return "unknown start place '" + s + "' on map '" + map.name() + "'";
    poses.push_back(place->pose);
  }
  if (poses.size() == 1) poses.resize(robots, poses.front());
  if (poses.size() != robots)
    return "got " + std::to_string(poses.size()) + " start poses for " + std::to_string(robots) + " robots";
  return poses;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cobot-robot: a CoBot that carries out its schedule from cobot-server as actions, navigates the "
      "building, stops for people, and can be interrupted by dialog."};
  cobot::dds::DdsOptions dds;
  cobot::dds::addDdsOptions(app, dds);
  std::string ids, map_file, config_file, start, pose, data_dir, pose_source = "localization",
                                                                 on_ask_timeout = "continue", log_level = "info";
  bool sim_clock = false;
  double ask_timeout_s = 20.0, stats_every_s = 0.0;
  unsigned seed = 1;
  app.add_option("--id", ids, "the robot's id; a comma-separated list hosts several robots in this process")
      ->required();
  app.add_option("--map", map_file, "building map (default: the shipped office floor)");
  std::string intent_model = cobot::dialog::defaultIntentModelPath().string();
  app.add_option("--intent-model", intent_model,
                 "the dialog's intent model, trained by the build from robot/dialog/corpus; 'none': the grammar alone")
      ->capture_default_str();
  app.add_option("--config", config_file,
                 "the robot's settings (YAML; deploy/robot.yaml lists every key); the flags below override it")
      ->check(CLI::ExistingFile);
  app.add_option("--start", start, "start place (id, name or alias); a comma-separated list, one per robot");
  app.add_option("--pose", pose, "start pose x,y,theta (m, m, rad); ';'-separated, one per robot");
  app.add_option("--pose-source", pose_source, "odometry | localization (scan matching on the map)")
      ->check(CLI::IsMember({"odometry", "localization"}))
      ->capture_default_str();
  app.add_flag("--sim-clock", sim_clock, "follow the simulator's clock topic instead of wall time");
  app.add_option("--data-dir", data_dir,
                 "folder for the dialog's knowledge base and logs (default: in memory, no log file)");
  app.add_option("--ask-timeout", ask_timeout_s, "seconds of fleet time an unanswered ask waits")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--on-ask-timeout", on_ask_timeout, "continue | fail: what an unanswered ask does")
      ->check(CLI::IsMember({"continue", "fail"}))
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the planner's random roadmap")->capture_default_str();
  app.add_option("--stats-every", stats_every_s,
                 "log a self-measurement line per robot (control ticks, scan age and localization time) every "
                 "this many seconds of fleet time; 0: never")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const auto robot_ids = split(ids, ',');
  if (robot_ids.empty()) {
    std::cerr << "cobot-robot: --id names no robot\n";
    return 2;
  }
  // A robot runs as its own identity; a process of several robots needs one that covers them all
  // (cobot-keys --process NAME:ID,ID).
  if (dds.identity.empty() && robot_ids.size() == 1) dds.identity = robot_ids.front();
  for (const auto& id : robot_ids)
    if (!cobot::dds::topics::validTopicPart(id)) {
      std::cerr << "cobot-robot: robot id '" << id
                << "' must be 1-64 letters, digits, '_', '.' or '-', starting with a letter or digit\n";
      return 2;
    }

  // Settings: cobot-robot's defaults, then --config, then the flags that were given.
  cobot::robot::RobotConfig settings;
  settings.pose_source = cobot::robot::PoseSourceKind::Localization;
  if (!config_file.empty()) {
    try {
      settings = cobot::robot::loadRobotConfig(config_file, settings);
    } catch (const cobot::ConfigError& e) {
      std::cerr << "cobot-robot: " << e.what() << "\n";
      return 2;
    }
  }
  if (app.count("--pose-source")) settings.pose_source = *cobot::robot::parsePoseSourceKind(pose_source);
  if (app.count("--ask-timeout"))
    settings.executive.ask_timeout = static_cast<cobot::TimeMs>(ask_timeout_s * cobot::kSecondMs);
  if (app.count("--on-ask-timeout"))
    settings.executive.on_ask_timeout =
        on_ask_timeout == "fail" ? cobot::executive::AskTimeout::Fail : cobot::executive::AskTimeout::Continue;

  try {
    std::optional<std::filesystem::path> log_file;
    if (!data_dir.empty()) {
      std::filesystem::create_directories(data_dir);
      log_file = std::filesystem::path(data_dir) / "logs" / ("cobot-robot-" + robot_ids.front() + ".log");
    }
    cobot::log::init("cobot-robot " + ids, log_level, log_file);

    auto loaded = cobot::loadMap(map_file.empty() ? cobot::defaultMapPath() : std::filesystem::path(map_file));
    if (auto* error = std::get_if<cobot::MapError>(&loaded)) {
      std::cerr << "cobot-robot: " << error->message() << "\n";
      return 2;
    }
    const auto& map = std::get<cobot::Map>(loaded);
    auto starts = startPoses(map, robot_ids.size(), start, pose);
    if (auto* error = std::get_if<std::string>(&starts)) {
      std::cerr << "cobot-robot: " << *error << "\n";
      return 2;
    }

    if (intent_model != "none") {
      std::ifstream model_file(intent_model);
      if (!model_file) {
        std::cerr << "cobot-robot: no intent model at " << intent_model
                  << " (the build trains it: cmake --build BUILD; or --intent-model none)\n";
        return 2;
      }
      try {
        settings.intent_model =
            std::make_shared<const cobot::dialog::IntentModel>(cobot::dialog::IntentModel::load(model_file));
      } catch (const std::runtime_error& e) {
        std::cerr << "cobot-robot: " << intent_model << ": " << e.what() << "\n";
        return 2;
      }
    }
    const cobot::TravelOracle oracle(map);
    cobot::navigation::seedPlanners(seed);
    cobot::navigation::GlobalPlanner planner(map);
    std::optional<cobot::dialog::KnowledgeBase> kb;
    if (data_dir.empty()) {
      kb.emplace(map);
    } else {
      const auto file = std::filesystem::path(data_dir) / ("knowledge-" + robot_ids.front() + ".sqlite");
      auto opened = cobot::dialog::KnowledgeBase::open(file, map);
      if (auto* error = std::get_if<std::string>(&opened)) {
        std::cerr << "cobot-robot: " << *error << "\n";
        return 1;
      }
      kb.emplace(std::move(std::get<cobot::dialog::KnowledgeBase>(opened)));
    }

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    cobot::dds::Node node(dds, "cobot-robot-" + robot_ids.front());
    cobot::SystemClock wall;
    cobot::SimClock sim;
    std::unique_ptr<cobot::dds::ClockFollower> follower;
    const cobot::Clock* clock = &wall;
    if (sim_clock) {
      follower = std::make_unique<cobot::dds::ClockFollower>(node, sim);
      follower->waitForClockUnless(g_stop);
      clock = &sim;
    }

    const auto& poses = std::get<std::vector<cobot::Pose2>>(starts);
    cobot::robot::RobotInputs inputs(node);
    std::vector<std::unique_ptr<cobot::robot::RobotNode>> robots;
    for (std::size_t i = 0; i < robot_ids.size(); ++i) {
      cobot::robot::RobotConfig config = settings;
      config.id = robot_ids[i];
      config.start = poses[i];
      robots.push_back(
          std::make_unique<cobot::robot::RobotNode>(node, inputs, oracle, planner, *kb, config, clock->now()));
    }
    inputs.listen();
    cobot::log::info("cobot-robot {} ready on domain {} (profile {}), map '{}', pose from {}, {} clock", ids,
                     dds.domain, dds.profile, map.name(),
                     settings.pose_source == cobot::robot::PoseSourceKind::Localization ? "localization" : "odometry",
                     sim_clock ? "sim" : "wall");

    std::vector<cobot::robot::RunnableRobot*> runnable;
    for (auto& r : robots) runnable.push_back(r.get());
    cobot::robot::RobotRunner runner(std::move(runnable), *clock,
                                     {.stats_every = static_cast<cobot::TimeMs>(stats_every_s * cobot::kSecondMs)});
    runner.run(g_stop);
    cobot::log::info("cobot-robot {} stopped", ids);
  } catch (const std::exception& e) {
    std::cerr << "cobot-robot: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
