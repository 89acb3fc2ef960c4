// The simulator's wire conversions: every world struct survives a round trip, and over-long
// keys are refused instead of being truncated.
#include "sim/dds/convert.h"

#include "common/dds/convert.h"
#include "common/dds/node.h"

#include <gtest/gtest.h>

namespace cobot::sim {
namespace {

template <typename Wire, typename Core>
void expectRoundTrip(const Core& core) {
  const Wire wire = dds::toWire<Wire>(core);
  EXPECT_EQ(dds::fromWire<Core>(wire), core);
}

TEST(SimConvert, OdometryRoundTrip) {
  expectRoundTrip<msg::Odometry>(Odometry{"cobot1", 1'800'000'000'123, {1.5, -2.25, 0.75}, {0.3, -0.1, 0.2}});
}

TEST(SimConvert, LaserScanRoundTripKeepsNoReturns) {
  LaserScan scan{"cobot2", 1'800'000'000'456, -2.0f, 0.0125f, 0.02f, 8.0f, {0.5f, kNoReturn, 7.99f, 0.02f}};
  expectRoundTrip<msg::LaserScan>(scan);
  const auto wire = dds::toWire<msg::LaserScan>(scan);
  EXPECT_GT(wire.ranges()[1], wire.range_max());  // the wire's "no return"
}

TEST(SimConvert, VelocityCommandRoundTrip) {
  expectRoundTrip<msg::VelocityCommand>(VelocityCommand{"cobot3", 42, {0.5, 0.25, -1.0}});
}

TEST(SimConvert, GroundTruthRoundTrip) {
  expectRoundTrip<msg::GroundTruthPose>(GroundTruth{"cobot1", 7, {3.0, 4.0, -3.0}});
}

TEST(SimConvert, PasserbyRoundTripForEveryActivity) {
  for (auto a : {Activity::Standing, Activity::Walking, Activity::Approaching, Activity::InFront, Activity::Leaving})
    expectRoundTrip<msg::PasserbyState>(PersonState{"ana", 99, {1, 2, 3}, 0.3, a});
}

TEST(SimConvert, UnknownActivityArrivesAsStanding) {
  auto wire = dds::toWire<msg::PasserbyState>(PersonState{"ana", 1, {}, 0.25, Activity::Walking});
  wire.activity("dancing");
  EXPECT_EQ(dds::fromWire<PersonState>(wire).activity, Activity::Standing);
}

TEST(SimConvert, OverLongKeysThrow) {
  const std::string id(dds::kMaxKeyLength + 1, 'r');
  EXPECT_THROW(dds::toWire<msg::Odometry>(Odometry{id, 0, {}, {}}), dds::DdsError);
  EXPECT_THROW(dds::toWire<msg::LaserScan>(LaserScan{.robot_id = id}), dds::DdsError);
  EXPECT_THROW(dds::toWire<msg::VelocityCommand>(VelocityCommand{id, 0, {}}), dds::DdsError);
  EXPECT_THROW(dds::toWire<msg::GroundTruthPose>(GroundTruth{id, 0, {}}), dds::DdsError);
  EXPECT_THROW(dds::toWire<msg::PasserbyState>(PersonState{.id = id}), dds::DdsError);
  EXPECT_NO_THROW(dds::toWire<msg::Odometry>(Odometry{std::string(dds::kMaxKeyLength, 'r'), 0, {}, {}}));
}

}  // namespace
}  // namespace cobot::sim
