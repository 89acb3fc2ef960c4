// The command lines of a simulated fleet as tests and benchmarks start it: cobot-server on the
// sim clock and cobot-sim know the same robots at the same start places, every process is on
// one DDS bus, and the simulator's clock starts at kFleetEpoch. What differs between runs (a
// scenario, robots the simulator spawns or robot processes of the caller's, log levels, the
// lockstep) the caller appends.
#pragma once

#include "common/dds/options.h"
#include "common/fleet.h"
#include "tests/testing/fleet_epoch.h"

#include <filesystem>
#include <string>
#include <vector>

namespace cobot::testing {

struct FleetLaunch {
  dds::DdsOptions dds;
  std::vector<RobotAt> robots;

  // --domain, --profile and, when one is set, --profiles: a fleet process on this bus.
  std::vector<std::string> ddsArgs() const {
    std::vector<std::string> args{"--domain", std::to_string(dds.domain), "--profile", dds.profile};
    if (!dds.profiles_file.empty()) args.insert(args.end(), {"--profiles", dds.profiles_file});
    return args;
  }
  // cobot-server on the sim clock, its database in `data_dir`, with the robots.
  std::vector<std::string> serverArgs(const std::filesystem::path& data_dir) const {
    return withRobotsOnTheBus({"--data-dir", data_dir.string(), "--sim-clock"});
  }
  // cobot-sim at `rate` (sim seconds per wall second, 0: as fast as it can) from kFleetEpoch,
  // with the robots at their start places.
  std::vector<std::string> simArgs(double rate) const {
    return withRobotsOnTheBus({"--rate", std::to_string(rate), "--start-time", fleetEpochText()});
  }

 private:
  // `args`, then what every fleet process of the launch takes: the robots and the bus.
  std::vector<std::string> withRobotsOnTheBus(std::vector<std::string> args) const {
    for (const auto& r : robots) args.insert(args.end(), {"--robot", r.robot + "@" + r.place});
    const auto bus = ddsArgs();
    args.insert(args.end(), bus.begin(), bus.end());
    return args;
  }
};

}  // namespace cobot::testing
