// The process plan: which processes a fleet file gives, their flags, order and readiness.
#include "deploy/launcher/plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

namespace cobot::deploy {
namespace {

using ::testing::ElementsAre;
namespace fs = std::filesystem;

FleetDefaults testDefaults() { return {.domain = 17, .data_root = "/data", .map = COBOT_DEFAULT_MAP}; }
const Binaries kBin{.dir = "/opt/cobot/bin"};

// The value after `flag` in argv ("" when absent).
std::string flag(const ProcessSpec& spec, const std::string& name) {
  auto it = std::find(spec.argv.begin(), spec.argv.end(), name);
  return it == spec.argv.end() || it + 1 == spec.argv.end() ? "" : *(it + 1);
}
bool has(const ProcessSpec& spec, const std::string& arg) {
  return std::find(spec.argv.begin(), spec.argv.end(), arg) != spec.argv.end();
}
std::vector<std::string> names(const std::vector<ProcessSpec>& specs) {
  std::vector<std::string> out;
  for (const auto& s : specs) out.push_back(s.name);
  return out;
}

TEST(Plan, OfficeFleetStartsSimThenServerThenRobots) {
  const Fleet fleet = loadFleet(fs::path(COBOT_SOURCE_DIR) / "deploy/fleet/office.yaml", testDefaults());
  const auto specs = planFleet(fleet, kBin);
  ASSERT_THAT(names(specs), ElementsAre("sim", "server", "cobot1", "cobot2", "cobot3", "web"));

  const auto& server = specs[1];
  EXPECT_EQ(server.argv[0], "/opt/cobot/bin/cobot-server");
  EXPECT_THAT(server.after, ElementsAre("sim"));  // it waits for the sim clock before it answers
  EXPECT_EQ(server.readiness, Readiness::ServerPing);
  EXPECT_EQ(flag(server, "--data-dir"), "/data/fleets/office/server");
  EXPECT_EQ(flag(server, "--map"), fleet.map.string());
  EXPECT_EQ(flag(server, "--domain"), "17");
  EXPECT_EQ(flag(server, "--profile"), "loopback");
  EXPECT_EQ(flag(server, "--robot"), "cobot1@elevator");
  EXPECT_EQ(std::count(server.argv.begin(), server.argv.end(), "--robot"), 3);
  EXPECT_TRUE(has(server, "--sim-clock"));
  EXPECT_EQ(server.log_file, fs::path("/data/fleets/office/logs/server.log"));

  const auto& sim = specs[0];
  EXPECT_EQ(sim.argv[0], "/opt/cobot/bin/cobot-sim");
  EXPECT_TRUE(sim.after.empty());
  EXPECT_EQ(sim.readiness, Readiness::SimClock);
  EXPECT_EQ(flag(sim, "--seed"), "1");
  EXPECT_EQ(flag(sim, "--rate"), "1");
  EXPECT_EQ(flag(sim, "--robot"), "cobot1@elevator");

  const auto& robot = specs[4];
  EXPECT_EQ(robot.argv[0], "/opt/cobot/bin/cobot-robot");
  EXPECT_THAT(robot.after, ElementsAre("sim", "server"));
  EXPECT_EQ(robot.readiness, Readiness::RobotStatus);
  EXPECT_EQ(robot.robot_id, "cobot3");
  EXPECT_EQ(flag(robot, "--id"), "cobot3");
  EXPECT_EQ(flag(robot, "--start"), "kitchen");
  EXPECT_EQ(flag(robot, "--data-dir"), "/data/fleets/office/robots/cobot3");
  EXPECT_TRUE(has(robot, "--sim-clock"));
  EXPECT_EQ(flag(robot, "--domain"), "17");

  const auto& web = specs[5];
  EXPECT_EQ(web.argv[0], "/opt/cobot/bin/cobot-web");
  EXPECT_THAT(web.after, ElementsAre("server"));
  EXPECT_EQ(flag(web, "--listen"), "127.0.0.1");
  EXPECT_EQ(flag(web, "--port"), "8080");
  EXPECT_EQ(flag(web, "--domain"), "17");
  EXPECT_FALSE(has(web, "--cert"));
}

TEST(Plan, ServerOnlyFleetRunsOnWallTime) {
  const auto specs =
      planFleet(parseFleet("server: {users: u.yaml, smtp: 'smtp://h:25'}\n", "lone.yaml", "/b", testDefaults()), kBin);
  ASSERT_THAT(names(specs), ElementsAre("server"));
  EXPECT_FALSE(has(specs[0], "--sim-clock"));
  EXPECT_FALSE(has(specs[0], "--robot"));
  EXPECT_EQ(flag(specs[0], "--users"), "/b/u.yaml");
  EXPECT_EQ(flag(specs[0], "--smtp"), "smtp://h:25");
  EXPECT_FALSE(has(specs[0], "--config"));
  EXPECT_FALSE(has(specs[0], "--profiles"));
}

TEST(Plan, DiscoveryServerComesFirst) {
  const auto specs =
      planFleet(parseFleet("dds: {profile: discovery_client, profiles: p.xml}\nrobots: [{id: r, start: lobby}]\n",
                           "ds.yaml", "/b", testDefaults()),
                kBin);
  ASSERT_THAT(names(specs), ElementsAre("discovery", "server", "r"));
  EXPECT_THAT(specs[0].argv, ElementsAre("/opt/cobot/bin/cobot-discovery", "--domain", "17", "--profile",
                                         "discovery_server", "--profiles", "/b/p.xml"));
  EXPECT_EQ(specs[0].readiness, Readiness::Started);
  EXPECT_THAT(specs[1].after, ElementsAre("discovery"));
  EXPECT_THAT(specs[2].after, ElementsAre("discovery", "server"));
  EXPECT_EQ(flag(specs[1], "--profile"), "discovery_client");
  EXPECT_EQ(flag(specs[2], "--profiles"), "/b/p.xml");
  EXPECT_THAT(fleetEnvironment(parseFleet("dds: {profile: discovery_client}\n", "ds.yaml", "/b", testDefaults())),
              ElementsAre(std::pair<std::string, std::string>{"ROS_DISCOVERY_SERVER", "127.0.0.1:11811"}));
  EXPECT_TRUE(fleetEnvironment(parseFleet("", "lone.yaml", "/b", testDefaults())).empty());
}

TEST(Plan, CommandLineQuotesWhatTheShellWould) {
  EXPECT_EQ(commandLine({"cobot-server", "--robot", "a@the meeting room", "--x", "it's", ""}),
            "cobot-server --robot 'a@the meeting room' --x 'it'\\''s' ''");
}

}  // namespace
}  // namespace cobot::deploy
