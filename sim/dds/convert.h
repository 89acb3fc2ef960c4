// convert() pairs between the simulated world's structs (sim/world) and the simulator's wire
// types (idl/Sim.idl), one pair per type, each round-trip tested. Stamps are copied as they
// are: the simulator adds its clock's start epoch to the world's stamps before publishing.
// Keys longer than the wire allows (@key string<64>) throw dds::DdsError.
#pragma once

#include "common/dds/types.h"
#include "common/time.h"
#include "sim/world/world.h"

#include <string>

namespace cobot::sim {

// A velocity command as the world takes it, with the robot it is for.
struct VelocityCommand {
  std::string robot_id;
  TimeMs stamp = 0;
  Twist twist;
  bool operator==(const VelocityCommand&) const = default;
};

void convert(const Odometry& in, msg::Odometry& out);
void convert(const msg::Odometry& in, Odometry& out);
void convert(const LaserScan& in, msg::LaserScan& out);
void convert(const msg::LaserScan& in, LaserScan& out);
void convert(const VelocityCommand& in, msg::VelocityCommand& out);
void convert(const msg::VelocityCommand& in, VelocityCommand& out);
void convert(const GroundTruth& in, msg::GroundTruthPose& out);
void convert(const msg::GroundTruthPose& in, GroundTruth& out);
// An activity name the world does not know arrives as Standing.
void convert(const PersonState& in, msg::PasserbyState& out);
void convert(const msg::PasserbyState& in, PersonState& out);

}  // namespace cobot::sim
