// The real cobot-sim process over DDS: its clock runs at the requested rate from the start
// epoch, odometry and scans arrive for its robot, a velocity command moves the robot, a
// scenario speaks to a robot once the robot reports, and the scenario's verdict is the exit code.
#include "tests/testing/process.h"
#include "common/dds/convert.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "sim/dds/convert.h"
#include "tests/testing/fleet_epoch.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>

namespace cobot::sim {
namespace {

using namespace std::chrono_literals;
using testing::ChildProcess;
using testing::kFleetEpoch;
using testing::TempDir;

std::filesystem::path simBinary() { return testing::binDir() / "cobot-sim"; }

std::vector<std::string> simArgs(std::vector<std::string> extra) {
  std::vector<std::string> args{"--domain", std::to_string(testing::testDomain()), "--start-time",
                                testing::fleetEpochText()};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// Waits (wall time, as a bound only) until `done` holds.
template <typename F>
bool eventually(F done, std::chrono::milliseconds timeout = 20s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

struct Latest {
  std::mutex mutex;
  std::optional<msg::SimClock> clock;
  std::optional<Odometry> odometry;
  std::optional<LaserScan> scan;
  std::optional<GroundTruth> truth;
  int odometry_count = 0;
};

TEST(SimProcess, ClockOdometryScansAndVelocityCommands) {
  TempDir dir("simproc");
  dds::Node node(dds::defaultDdsOptions(), "simproc-test");
  Latest latest;
  auto clock = node.reader<msg::SimClock>(dds::topics::kSimClock, dds::qos::kClock, [&](const msg::SimClock& c) {
    std::lock_guard lock(latest.mutex);
    latest.clock = c;
  });
  auto odometry = node.reader<msg::Odometry>(dds::topics::robot("r1", dds::topics::kOdometry), dds::qos::kStream,
                                             [&](const msg::Odometry& m) {
                                               std::lock_guard lock(latest.mutex);
                                               latest.odometry = dds::fromWire<Odometry>(m);
                                               ++latest.odometry_count;
                                             });
  auto scans = node.reader<msg::LaserScan>(dds::topics::robot("r1", dds::topics::kLaserScan), dds::qos::kStream,
                                           [&](const msg::LaserScan& m) {
                                             std::lock_guard lock(latest.mutex);
                                             latest.scan = dds::fromWire<LaserScan>(m);
                                           });
  auto truth = node.reader<msg::GroundTruthPose>(dds::topics::kGroundTruth, dds::qos::kStream,
                                                 [&](const msg::GroundTruthPose& m) {
                                                   std::lock_guard lock(latest.mutex);
                                                   latest.truth = dds::fromWire<GroundTruth>(m);
                                                 });
  auto commands =
      node.writer<msg::VelocityCommand>(dds::topics::robot("r1", dds::topics::kVelocityCommand), dds::qos::kStream);

  const auto picture = dir.path() / "world.svg";
  ChildProcess sim(simBinary(),
                   simArgs({"--robot", "r1@lobby", "--rate", "5", "--duration", "600", "--picture", picture.string()}),
                   dir.path() / "sim.log");
  auto clockNow = [&]() -> std::optional<msg::SimClock> {
    std::lock_guard lock(latest.mutex);
    return latest.clock;
  };
  ASSERT_TRUE(eventually([&] { return clockNow().has_value(); })) << sim.output();
  const auto first = *clockNow();
  EXPECT_GE(first.sim_time_ms(), kFleetEpoch);
  EXPECT_EQ(first.rate(), 5.0);

  // The clock runs at about the rate: never ahead of it (pacing), not far behind on a busy machine.
  const auto wall0 = std::chrono::steady_clock::now();
  const TimeMs sim0 = clockNow()->sim_time_ms();
  std::this_thread::sleep_for(2s);
  const auto wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count();
  const double ratio = (clockNow()->sim_time_ms() - sim0) / wall_ms;
  EXPECT_LE(ratio, 5.0 * 1.1);
  EXPECT_GE(ratio, 5.0 * 0.3);

  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(latest.mutex);
    return latest.odometry && latest.scan && latest.truth;
  }));
  Pose2 start_truth;
  {
    std::lock_guard lock(latest.mutex);
    EXPECT_EQ(latest.odometry->robot_id, "r1");
    EXPECT_GE(latest.odometry->stamp, kFleetEpoch);
    EXPECT_EQ(latest.scan->robot_id, "r1");
    EXPECT_GE(latest.scan->stamp, kFleetEpoch);
    EXPECT_EQ(latest.scan->ranges.size(), 361u);
    EXPECT_EQ(latest.odometry->twist, Twist{});
    start_truth = latest.truth->pose;
  }

  // Drive sideways-free straight ahead (the lobby faces open floor) until the odometry shows 0.5 m.
  ASSERT_TRUE(commands->waitForReaders(1, 10s));
  auto travelled = [&] {
    std::lock_guard lock(latest.mutex);
    return latest.odometry->pose.position().norm();
  };
  const bool moved = eventually([&] {
    commands->write(dds::toWire<msg::VelocityCommand>(VelocityCommand{"r1", clockNow()->sim_time_ms(), {0.3, 0, 0}}));
    return travelled() > 0.5;
  });
  EXPECT_TRUE(moved) << sim.output();
  {
    std::lock_guard lock(latest.mutex);
    EXPECT_GT(latest.odometry->twist.vx, 0.1);
    EXPECT_GT((latest.truth->pose.position() - start_truth.position()).norm(), 0.3);
  }

  sim.signal(SIGTERM);
  EXPECT_EQ(sim.waitExit(20s), 0) << sim.output();
  ASSERT_TRUE(std::filesystem::exists(picture));
  std::ifstream in(picture);
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("r1"), std::string::npos);
}

void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

TEST(SimProcess, ScenarioVerdictIsTheExitCode) {
  TempDir dir("simproc");
  writeFile(dir.path() / "pass.yaml", "expect:\n  - reaches_place: {robot: r1, place: lobby, by: 2s}\n");
  writeFile(dir.path() / "fail.yaml", "expect:\n  - reaches_place: {robot: r1, place: \"7405\", by: 2s}\n");
  ChildProcess pass(
      simBinary(),
      simArgs({"--robot", "r1@lobby", "--rate", "0", "--wait", "0", "--scenario", (dir.path() / "pass.yaml").string()}),
      dir.path() / "pass.log");
  ChildProcess fail(
      simBinary(),
      simArgs({"--robot", "r1@lobby", "--rate", "0", "--wait", "0", "--scenario", (dir.path() / "fail.yaml").string()}),
      dir.path() / "fail.log");
  EXPECT_EQ(pass.waitExit(30s), 0) << pass.output();
  EXPECT_NE(pass.output().find("all expectations passed"), std::string::npos) << pass.output();
  EXPECT_EQ(fail.waitExit(30s), 1) << fail.output();
  EXPECT_NE(fail.output().find("FAILED"), std::string::npos) << fail.output();
  EXPECT_NE(fail.output().find("closest"), std::string::npos) << fail.output();
}

TEST(SimProcess, BadArgumentsAreRefused) {
  TempDir dir("simproc");
  ChildProcess unknown(simBinary(), simArgs({"--robot", "r1@nowhere"}), dir.path() / "a.log");
  EXPECT_EQ(unknown.waitExit(20s), 2) << unknown.output();
  EXPECT_NE(unknown.output().find("nowhere"), std::string::npos);
  ChildProcess help(simBinary(), {"--help"}, dir.path() / "b.log");
  EXPECT_EQ(help.waitExit(20s), 0);
  for (const char* flag : {"--map", "--robot", "--seed", "--rate", "--scenario", "--picture", "--picture-every",
                           "--duration", "--start-time", "--domain", "--profile", "--spawn-robots"})
    EXPECT_NE(help.output().find(flag), std::string::npos) << flag;
}

// A scenario waits (clock paused) until its robot reports, says its lines at their sim times,
// and judges the robot's reply that comes back over DDS.
TEST(SimProcess, ScenarioSpeaksToTheRobotAndHearsItsReply) {
  TempDir dir("simproc");
  dds::Node node(dds::defaultDdsOptions(), "simproc-test");
  std::mutex mutex;
  std::vector<msg::DialogInput> inputs;
  std::optional<msg::SimClock> clock;
  // The dialog's endpoints: "stream" matches cobot-sim's whichever profile it got (sim_node.cc).
  auto input_reader = node.reader<msg::DialogInput>(dds::topics::robot("r1", dds::topics::kDialogInput),
                                                    dds::qos::kStream, [&](const msg::DialogInput& m) {
                                                      std::lock_guard lock(mutex);
                                                      inputs.push_back(m);
                                                    });
  auto clock_reader = node.reader<msg::SimClock>(dds::topics::kSimClock, dds::qos::kClock, [&](const msg::SimClock& c) {
    std::lock_guard lock(mutex);
    clock = c;
  });
  auto status = node.writer<msg::RobotStatus>(dds::topics::robot("r1", dds::topics::kStatus), dds::qos::kStatus);
  auto replies =
      node.writer<msg::DialogOutput>(dds::topics::robot("r1", dds::topics::kDialogOutput), dds::qos::kStream);
  writeFile(dir.path() / "talk.yaml", R"(
duration: 60s
actions:
  - at: 1s
    press_speak: {robot: r1, person: ana}
  - at: +1s
    say: {robot: r1, person: ana, text: "What are you doing?"}
expect:
  - reply_contains: {robot: r1, phrase: "going to", by: 50s}
)");
  ChildProcess sim(simBinary(),
                   simArgs({"--robot", "r1@lobby", "--rate", "2", "--wait", "60", "--scenario",
                            (dir.path() / "talk.yaml").string()}),
                   dir.path() / "sim.log");
  // The clock stays paused at the epoch until r1 reports.
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(mutex);
    return clock.has_value();
  })) << sim.output();
  EXPECT_TRUE(clock->paused());
  EXPECT_EQ(clock->sim_time_ms(), kFleetEpoch);
  ASSERT_TRUE(input_reader->waitForWriters(1, 20s));
  ASSERT_TRUE(replies->waitForReaders(1, 20s));
  ASSERT_TRUE(eventually([&] {
    status->write(dds::toWire<msg::RobotStatus>(RobotStatus{.robot = "r1", .stamp = kFleetEpoch}));
    std::lock_guard lock(mutex);
    return !clock->paused();
  })) << sim.output();

  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(mutex);
    return inputs.size() >= 2;
  })) << sim.output();
  {
    std::lock_guard lock(mutex);
    EXPECT_EQ(inputs[0].robot_id(), "r1");
    EXPECT_TRUE(inputs[0].speak_button());
    EXPECT_EQ(inputs[0].speaker_id(), "ana");
    EXPECT_EQ(inputs[0].stamp_ms(), kFleetEpoch + 1000);
    EXPECT_FALSE(inputs[1].speak_button());
    EXPECT_EQ(inputs[1].text(), "What are you doing?");
    EXPECT_EQ(inputs[1].stamp_ms(), kFleetEpoch + 2000);
  }
  msg::DialogOutput reply;
  reply.robot_id("r1");
  reply.stamp_ms(kFleetEpoch + 3000);
  reply.text("I am going to the lobby.");
  replies->write(reply);
  EXPECT_EQ(sim.waitExit(40s), 0) << sim.output();
  EXPECT_NE(sim.output().find("replied at"), std::string::npos) << sim.output();
}

}  // namespace
}  // namespace cobot::sim
