#include "sim/dds/simulation.h"

#include "common/log.h"
#include "sim/world/picture.h"

#include <iostream>
#include <stdexcept>
#include <thread>

namespace cobot::sim {
namespace {

// What a scenario does outside the world: DDS for the fleet, and the robot processes when
// the simulator owns them.
class Fleet final : public FleetPort {
 public:
  Fleet(SimNode& node, RobotProcesses* processes, std::chrono::milliseconds timeout)
      : node_(node), processes_(processes), timeout_(timeout) {}
  std::optional<BookingReply> book(const BookingRequest& request) override { return node_.book(request, timeout_); }
  void say(const Utterance& utterance, TimeMs fleet_time) override { node_.say(utterance, fleet_time); }
  void stopProcess(const std::string& robot) override {
    if (processes_) processes_->kill(robot);
  }
  void startProcess(const std::string& robot, const Pose2& at) override {
    if (processes_) processes_->start(robot, {"--pose", fmt::format("{:.3f},{:.3f},{:.4f}", at.x, at.y, at.theta)});
  }

 private:
  SimNode& node_;
  RobotProcesses* processes_;
  std::chrono::milliseconds timeout_;
};

constexpr const char* kTrailColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                         "#8c564b", "#e377c2", "#17becf", "#bcbd22"};
constexpr double kTrailStep = 0.05;  // metres between recorded trail points

}  // namespace

void SimulationOptions::validate(TimeMs tick_ms) const {
  if (!(rate >= 0.0)) throw std::invalid_argument("rate: must be >= 0 (0: as fast as possible)");
  if (clock_period_ms <= 0 || clock_period_ms % tick_ms != 0)
    throw std::invalid_argument("clock_period_ms: must be a positive multiple of the tick (" + std::to_string(tick_ms) +
                                " ms)");
  if (duration && *duration <= 0) throw std::invalid_argument("duration: must be positive");
  if (robot_tick_ms <= 0) throw std::invalid_argument("robot_tick_ms: must be positive");
  if (picture_every_ms < 0) throw std::invalid_argument("picture_every_ms: must be >= 0");
}

Simulation::Simulation(World& world, SimNode& node, SimulationOptions options, ScenarioExecutor* executor,
                       RobotProcesses* processes)
    : world_(world),
      node_(node),
      options_(std::move(options)),
      executor_(executor),
      processes_(processes),
      lockstep_(options_.robot_tick_ms) {
  options_.validate(world_.options().tick_ms);
  for (const auto& r : world_.robots()) trails_[r.id].push_back(r.pose.position());
}

void Simulation::waitForFleet(const std::atomic<bool>& stop) {
  const auto deadline = std::chrono::steady_clock::now() + options_.wait_fleet;
  bool server = !options_.wait_for_server;
  // A robot is up when it reported a status, or (robots report on the fleet clock, which is
  // paused) when as many command writers as robots matched.
  auto missing = [&] {
    std::vector<std::string> out;
    if (node_.commandWriters() >= static_cast<int>(options_.wait_for_robots.size())) return out;
    const auto seen = node_.robotsSeen();
    for (const auto& id : options_.wait_for_robots)
      if (!seen.count(id)) out.push_back(id);
    return out;
  };
  // The clock is published (paused) meanwhile: the server and the robots wait for its first sample.
  while (!stop) {
    node_.publishClock(options_.epoch, options_.rate, true);
    if (!server)
      server = node_.waitForServer(std::chrono::milliseconds(100));
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto left = missing();
    if (server && left.empty()) return;
    if (std::chrono::steady_clock::now() >= deadline) {
      if (!server)
        log::warn("no cobot-server answered within {} s; starting anyway", options_.wait_fleet.count() / 1000.0);
      for (const auto& id : left) log::warn("no status from robot '{}' yet; starting anyway", id);
      return;
    }
  }
}

void Simulation::waitForRobots(TimeMs fleet_time, const std::atomic<bool>& stop) {
  const auto give_up = std::chrono::steady_clock::now() + options_.lockstep_patience;
  while (!stop) {
    const auto ticks = node_.robotTicks();
    const auto behind = lockstep_.behind(ticks, fleet_time);
    if (behind.empty()) return;
    if (std::chrono::steady_clock::now() >= give_up) {
      for (const auto& robot : behind)
        log::warn("robot '{}' has not ticked since {} ({} s of wall time): the clock goes on without it until it does",
                  robot, formatIso8601(ticks.at(robot)), options_.lockstep_patience.count() / 1000.0);
      lockstep_.letGo(behind, ticks);
      return;
    }
    node_.waitForTick(std::chrono::milliseconds(2));
  }
}

void Simulation::record(const std::vector<GroundTruth>& poses) {
  for (const auto& p : poses) {
    auto& trail = trails_[p.robot_id];
    const Vec2 at = p.pose.position();
    if (trail.empty() || (at - trail.back()).norm() >= kTrailStep) trail.push_back(at);
  }
}

void Simulation::writePicture() const {
  if (options_.picture.empty()) return;
  SvgLayers layers = worldLayers(world_, "cobot-sim at " + formatIso8601(options_.epoch + world_.now()));
  std::size_t i = 0;
  for (const auto& [robot, trail] : trails_) {
    SvgPolyline line;
    line.points = trail;
    line.colour = kTrailColours[i++ % std::size(kTrailColours)];
    line.width = 0.06;
    layers.polylines.push_back(std::move(line));
  }
  try {
    writeSvg(options_.picture, world_.map(), layers);
  } catch (const std::exception& e) {
    log::warn("picture: {}", e.what());
  }
}

int Simulation::run(const std::atomic<bool>& stop, std::atomic<bool>& picture_requested) {
  Fleet fleet(node_, processes_, options_.booking_timeout);
  if (options_.wait_fleet.count() > 0) waitForFleet(stop);
  log::info("sim clock starts at {} (rate {})", formatIso8601(options_.epoch), options_.rate);

  auto wall_start = std::chrono::steady_clock::now();
  TimeMs next_picture = options_.picture_every_ms;
  bool warned_late = false;
  while (!stop) {
    for (const auto& c : node_.takeCommands()) world_.command(c.robot_id, c.twist);  // a stopped robot refuses
    if (executor_) {
      for (const auto& e : node_.takeTaskEvents()) executor_->taskEvent(e);
      for (const auto& r : node_.takeReplies()) executor_->reply(r.robot, r.text, r.stamp);
      executor_->runDue(world_, fleet);
    }
    const StepOutput out = world_.step(options_.clock_period_ms);
    node_.publish(out, options_.epoch);
    node_.publishClock(options_.epoch + world_.now(), options_.rate, false);
    if (options_.lockstep) waitForRobots(options_.epoch + world_.now(), stop);
    record(out.ground_truth);
    if (executor_) executor_->groundTruth(out.ground_truth);

    const TimeMs now = world_.now();
    if ((options_.picture_every_ms > 0 && now >= next_picture) || picture_requested.exchange(false)) {
      writePicture();
      while (options_.picture_every_ms > 0 && next_picture <= now) next_picture += options_.picture_every_ms;
    }
    if (options_.duration && now >= *options_.duration) break;
    if (executor_ && executor_->finished(now)) break;

    if (options_.rate > 0.0) {
      const auto due = wall_start + std::chrono::microseconds(static_cast<std::int64_t>(now * 1000.0 / options_.rate));
      const auto wall = std::chrono::steady_clock::now();
      if (wall < due) {
        std::this_thread::sleep_until(due);
      } else if (options_.lockstep) {
        // Held back by the robots (or the machine): the clock goes on at its rate from here,
        // never faster to catch up (the server and the people work on wall time).
        wall_start += wall - due;
        if (!warned_late && wall - due > std::chrono::seconds(1)) {
          warned_late = true;
          log::info("the simulation runs slower than rate {}: it waits for its robots (at sim {})", options_.rate,
                    formatSimTime(now));
        }
      } else if (!warned_late && wall - due > std::chrono::seconds(1)) {
        warned_late = true;
        log::warn("the simulation runs more than 1 s behind rate {} (at sim {})", options_.rate, formatSimTime(now));
      }
    }
  }
  writePicture();
  log::info("simulation ended at sim {}", formatSimTime(world_.now()));
  return report();
}

int Simulation::report() const {
  if (!executor_) return 0;
  const auto results = executor_->results(world_.now(), true);
  std::cout << "scenario '" << executor_->scenario().name << "' at " << formatSimTime(world_.now()) << ":\n";
  for (const auto& r : results)
    std::cout << "  " << toString(r.verdict) << ": " << r.description << " (line " << r.line << "): " << r.reason
              << "\n";
  for (const auto& p : executor_->problems()) std::cout << "  problem: " << p << "\n";
  const bool ok = allPassed(results) && executor_->problems().empty();
  std::cout << (ok ? "all expectations passed\n" : "FAILED\n");
  std::cout.flush();
  return ok ? 0 : 1;
}

}  // namespace cobot::sim
