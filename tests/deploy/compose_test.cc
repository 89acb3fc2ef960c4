// deploy/compose.yaml: Debian's `docker-compose config` accepts it (skipped when docker-compose
// is not installed), and it runs the same processes as the launcher, all on the udp profile
// (secure_udp when COBOT_DDS_PROFILE says so, with the keys mounted at /keys).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include "tests/testing/shell.h"

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using ::testing::Contains;

const std::string kCompose = COBOT_SOURCE_DIR "/deploy/compose.yaml";

using cobot::testing::CommandResult;

CommandResult run(const std::string& command) { return cobot::testing::runCommand(command); }

bool haveDockerCompose() { return run("command -v docker-compose").code == 0; }

std::vector<std::string> command(const YAML::Node& service) {
  std::vector<std::string> out;
  for (const auto& arg : service["command"]) out.push_back(arg.as<std::string>());
  return out;
}

// The value after `flag` in a command ("" when absent).
std::string flag(const std::vector<std::string>& argv, const std::string& name) {
  auto it = std::find(argv.begin(), argv.end(), name);
  return it == argv.end() || it + 1 == argv.end() ? "" : *(it + 1);
}

// `profile`: what --profile reads in the file as written, or resolved by docker-compose.
void expectFleetServices(const YAML::Node& services, const std::string& profile) {
  ASSERT_TRUE(services.IsMap());
  for (const char* name : {"server", "sim", "cobot1", "cobot2", "cobot3"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(services[name].IsDefined());
    const auto argv = command(services[name]);
    ASSERT_FALSE(argv.empty());
    // udp unless COBOT_DDS_PROFILE says (secure_udp): separate IPC namespaces, no shared memory.
    EXPECT_EQ(flag(argv, "--profile"), profile);
  }
  EXPECT_EQ(command(services["server"])[0], "cobot-server");
  EXPECT_THAT(command(services["server"]), Contains("--sim-clock"));
  EXPECT_EQ(command(services["sim"])[0], "cobot-sim");
  EXPECT_EQ(command(services["cobot2"])[0], "cobot-robot");
  EXPECT_EQ(flag(command(services["cobot2"]), "--id"), "cobot2");
  EXPECT_TRUE(services["server"]["healthcheck"].IsDefined());
  ASSERT_TRUE(services["web"].IsDefined());
  EXPECT_EQ(command(services["web"])[0], "cobot-web");
  EXPECT_EQ(flag(command(services["web"]), "--profile"), profile);
  // Published on the host's loopback only.
  ASSERT_TRUE(services["web"]["ports"].IsSequence());
  const YAML::Node port = services["web"]["ports"][0];
  const std::string published = port.IsScalar() ? port.as<std::string>() : port["host_ip"].as<std::string>("");
  EXPECT_EQ(published.rfind("127.0.0.1", 0), 0u) << published;
}

TEST(Compose, RunsTheFleetOnTheUdpProfile) {
  expectFleetServices(YAML::LoadFile(kCompose)["services"], "${COBOT_DDS_PROFILE:-udp}");
}

TEST(Compose, DockerComposeConfigAcceptsIt) {
  if (!haveDockerCompose()) GTEST_SKIP() << "docker-compose is not installed (apt-get install docker-compose)";
  // `config` validates against the compose schema and prints the file resolved.
  const auto r = run("env -u COBOT_DDS_PROFILE docker-compose -f " + kCompose + " config");
  ASSERT_EQ(r.code, 0) << r.out;
  expectFleetServices(YAML::Load(r.out)["services"], "udp");
  const auto secure = run("COBOT_DDS_PROFILE=secure_udp docker-compose -f " + kCompose + " config");
  ASSERT_EQ(secure.code, 0) << secure.out;
  expectFleetServices(YAML::Load(secure.out)["services"], "secure_udp");
  const auto services = run("docker-compose -f " + kCompose + " config --services");
  EXPECT_EQ(services.code, 0) << services.out;
}

TEST(Compose, DockerfileIsMultiStageFromDebian12) {
  std::FILE* f = std::fopen(COBOT_SOURCE_DIR "/deploy/Dockerfile", "r");
  ASSERT_NE(f, nullptr);
  std::vector<std::string> from;
  char line[1024];
  while (std::fgets(line, sizeof line, f))
    if (std::string(line).rfind("FROM ", 0) == 0) from.push_back(line);
  std::fclose(f);
  ASSERT_EQ(from.size(), 2u);
  EXPECT_EQ(from[0], "FROM debian:bookworm AS build\n");
  EXPECT_EQ(from[1], "FROM debian:bookworm AS runtime\n");
}

}  // namespace
