// Fleet files: the shipped one, every key read, and each kind of bad input rejected with the
// file, the line and the key.
#include "deploy/launcher/fleet.h"
#include "common/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace cobot::deploy {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const fs::path kFleetDir = fs::path(COBOT_SOURCE_DIR) / "deploy" / "fleet";

FleetDefaults testDefaults() { return {.domain = 17, .data_root = "/data/root", .map = COBOT_DEFAULT_MAP}; }

Fleet parse(const std::string& yaml) { return parseFleet(yaml, "f.yaml", "/base", testDefaults()); }

// The message of the ConfigError `yaml` raises ("" when it raises none).
std::string errorOf(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FleetFile, ShippedOfficeFleet) {
  const Fleet fleet = loadFleet(kFleetDir / "office.yaml", testDefaults());
  EXPECT_EQ(fleet.name, "office");
  EXPECT_EQ(fleet.map, (kFleetDir / "../maps/office_floor.yaml").lexically_normal());
  EXPECT_EQ(fleet.data_dir, fs::path("/data/root/fleets/office"));
  EXPECT_EQ(fleet.dds.domain, 17);  // from the environment's default
  EXPECT_EQ(fleet.dds.profile, "loopback");
  EXPECT_FALSE(fleet.dds.discovery_server);
  ASSERT_TRUE(fleet.sim);
  EXPECT_EQ(fleet.sim->seed, 1u);
  ASSERT_EQ(fleet.robots.size(), 3u);
  EXPECT_EQ(fleet.robots[0].id, "cobot1");
  EXPECT_EQ(fleet.robots[0].start, "elevator");
  EXPECT_EQ(fleet.robots[2].start, "kitchen");
  EXPECT_EQ(fleet.restart.policy, RestartOptions::Policy::OnFailure);
  ASSERT_TRUE(fleet.web);
  EXPECT_EQ(fleet.web->listen, "127.0.0.1");
  EXPECT_EQ(fleet.web->port, 8080);
}

TEST(FleetFile, TheWebsiteSection) {
  EXPECT_FALSE(parse("name: lone\n").web);
  const Fleet fleet = parse("name: site\nweb:\n  port: 0\n  cert: c.pem\n  key: k.pem\n");
  ASSERT_TRUE(fleet.web);
  EXPECT_EQ(fleet.web->port, 0);
  EXPECT_EQ(fleet.web->cert.filename(), "c.pem");
  EXPECT_THAT(errorOf("name: site\nweb:\n  port: 70000\n"), HasSubstr("port"));
  EXPECT_THAT(errorOf("name: site\nweb:\n  cert: c.pem\n"), HasSubstr("key"));
  EXPECT_THAT(errorOf("name: site\nweb:\n  colour: red\n"), HasSubstr("unknown key 'colour'"));
}

TEST(FleetFile, ServerOnlyFleetTakesDefaults) {
  const Fleet fleet = parse("name: lone\n");
  EXPECT_EQ(fleet.map, fs::path(COBOT_DEFAULT_MAP));
  EXPECT_EQ(fleet.data_dir, fs::path("/data/root/fleets/lone"));
  EXPECT_FALSE(fleet.sim);
  EXPECT_TRUE(fleet.robots.empty());
  EXPECT_EQ(fleet.restart.backoff_initial, 500);
}

TEST(FleetFile, NameDefaultsToTheFileName) {
  EXPECT_EQ(parseFleet("", "dir/night.yaml", "/b", testDefaults()).name, "night");
}

TEST(FleetFile, EveryKeyIsRead) {
  const Fleet fleet = parse(R"(name: full
data_dir: data
dds:
  domain: 5
  profile: discovery_client
  discovery_server: {profile: my_server, address: '10.0.0.5:14520'}
server:
  config: server.yaml
  users: /etc/users.yaml
  smtp: smtp://127.0.0.1:2525
  log_level: debug
sim:
  rate: 4
  seed: 99
  scenario: s.yaml
  picture: p.svg
robots:
  - {id: a, start: "7405"}
  - {id: b, start: the meeting room}
restart:
  policy: always
  backoff_initial_ms: 100
  backoff_max_ms: 800
  stable_after_ms: 2000
  ready_timeout_ms: 9000
  stop_grace_ms: 300
)");
  EXPECT_EQ(fleet.data_dir, fs::path("/base/data"));
  EXPECT_EQ(fleet.dds.domain, 5);
  ASSERT_TRUE(fleet.dds.discovery_server);
  EXPECT_EQ(fleet.dds.discovery_server->profile, "my_server");
  EXPECT_EQ(fleet.dds.discovery_server->address, "10.0.0.5:14520");
  EXPECT_EQ(fleet.server.config, fs::path("/base/server.yaml"));
  EXPECT_EQ(fleet.server.users, fs::path("/etc/users.yaml"));
  EXPECT_EQ(fleet.server.smtp, "smtp://127.0.0.1:2525");
  EXPECT_EQ(fleet.server.log_level, "debug");
  EXPECT_DOUBLE_EQ(fleet.sim->rate, 4.0);
  EXPECT_EQ(fleet.sim->scenario, fs::path("/base/s.yaml"));
  EXPECT_EQ(fleet.sim->picture, fs::path("/base/p.svg"));
  EXPECT_EQ(fleet.robots[1].start, "the meeting room");
  EXPECT_EQ(fleet.restart.policy, RestartOptions::Policy::Always);
  EXPECT_EQ(fleet.restart.backoff_initial, 100);
  EXPECT_EQ(fleet.restart.backoff_max, 800);
  EXPECT_EQ(fleet.restart.stable_after, 2000);
  EXPECT_EQ(fleet.restart.ready_timeout, 9000);
  EXPECT_EQ(fleet.restart.stop_grace, 300);
}

TEST(FleetFile, DiscoveryClientProfileStartsADefaultServer) {
  const Fleet fleet = parse("dds: {profile: discovery_client}\n");
  ASSERT_TRUE(fleet.dds.discovery_server);
  EXPECT_EQ(fleet.dds.discovery_server->profile, "discovery_server");
  EXPECT_EQ(fleet.dds.discovery_server->address, "127.0.0.1:11811");
  EXPECT_FALSE(parse("dds: {profile: udp}\n").dds.discovery_server);
  EXPECT_TRUE(parse("dds: {profile: loopback, discovery_server: {}}\n").dds.discovery_server);
}

TEST(FleetFile, UnknownKeysNameFileLineAndKey) {
  EXPECT_THAT(errorOf("name: x\nrobts: []\n"), HasSubstr("f.yaml:2: unknown key 'robts'"));
  EXPECT_THAT(errorOf("name: x\nserver:\n  log_level: info\n  smpt: x\n"),
              HasSubstr("f.yaml:4 (server): unknown key 'smpt'"));
  EXPECT_THAT(errorOf("robots:\n  - id: a\n    start: lobby\n    sped: 2\n"),
              HasSubstr("f.yaml:4 (robots[0]): unknown key 'sped'"));
  EXPECT_THAT(errorOf("dds:\n  domian: 3\n"), HasSubstr("f.yaml:2 (dds): unknown key 'domian'"));
}

TEST(FleetFile, BadValuesNameTheirLine) {
  EXPECT_THAT(errorOf("sim:\n  rate: fast\n"), HasSubstr("f.yaml:2 (sim): wrong type for 'rate'"));
  EXPECT_THAT(errorOf("sim:\n  rate: -1\n"), HasSubstr("f.yaml:2 (sim): rate must be 0 (as fast as possible) or more"));
  EXPECT_THAT(errorOf("name: x\nsim:\n  rate: 2\n"), HasSubstr("f.yaml:2: a simulator needs robots"));
  EXPECT_THAT(errorOf("dds:\n  domain: 300\n"), HasSubstr("f.yaml:2 (dds): domain must be 0..232"));
  EXPECT_THAT(errorOf("dds:\n  profile: wifi\n"), HasSubstr("f.yaml:2 (dds): unknown profile 'wifi'"));
  EXPECT_THAT(errorOf("server:\n  log_level: loud\n"), HasSubstr("f.yaml:2 (server): unknown log level 'loud'"));
  EXPECT_THAT(errorOf("restart:\n  policy: sometimes\n"), HasSubstr("f.yaml:2 (restart): unknown restart policy"));
  EXPECT_THAT(errorOf("restart:\n  backoff_initial_ms: 0\n"),
              HasSubstr("f.yaml:2 (restart): 'backoff_initial_ms' must be positive"));
  EXPECT_THAT(errorOf("restart:\n  backoff_initial_ms: 900\n  backoff_max_ms: 800\n"),
              HasSubstr("f.yaml:3 (restart): backoff_max_ms must be at least"));
  EXPECT_THAT(errorOf("name: a b\n"), HasSubstr("f.yaml:1: fleet name 'a b'"));
  EXPECT_THAT(errorOf("dds:\n  discovery_server:\n    address: localhost\n"),
              HasSubstr("f.yaml:3 (dds.discovery_server): address must be HOST:PORT, got 'localhost'"));
}

TEST(FleetFile, BadRobotsNameTheirLine) {
  EXPECT_THAT(errorOf("robots:\n  - start: lobby\n"), HasSubstr("f.yaml:2 (robots[0]): missing required key 'id'"));
  EXPECT_THAT(errorOf("robots:\n  - id: a\n"), HasSubstr("(robots[0]): missing required key 'start'"));
  EXPECT_THAT(errorOf("robots:\n  - id: a\n    start: lobby\n  - id: a\n    start: elevator\n"),
              HasSubstr("f.yaml:4 (robots[1]): robot id 'a' is used twice"));
  EXPECT_THAT(errorOf("robots:\n  - id: server\n    start: lobby\n"),
              HasSubstr("robot id 'server' is used twice (or is a process name)"));
  EXPECT_THAT(errorOf("robots:\n  - id: a\n    start: Room 9999\n"),
              HasSubstr("f.yaml:3 (robots[0]): unknown start place 'Room 9999' on map"));
  EXPECT_THAT(errorOf("robots:\n  - id: a/b\n    start: lobby\n"), HasSubstr("f.yaml:2 (robots[0]): robot id 'a/b'"));
  EXPECT_THAT(errorOf("robots: cobot1\n"), HasSubstr("f.yaml:1: 'robots' must be a list"));
}

TEST(FleetFile, BrokenYamlAndMissingFiles) {
  EXPECT_THAT(errorOf("name: [x\n"), HasSubstr("f.yaml:2"));
  EXPECT_THAT(errorOf("map: nowhere.yaml\n"), HasSubstr("f.yaml:1: "));
  EXPECT_THROW(loadFleet("/nonexistent/fleet.yaml", testDefaults()), ConfigError);
}

}  // namespace
}  // namespace cobot::deploy
