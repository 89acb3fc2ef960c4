// One real fleet: `cobot-launch up` on a server-only fleet file, the server ready and answering
// `cobotctl ping`, a SIGKILLed server restarted by the launcher, and `cobot-launch down` leaving
// no process behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include "tests/testing/shell.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;
using ::testing::HasSubstr;

std::string env(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

const std::string kBin = env("COBOT_BIN_DIR", COBOT_BINARY_DIR "/bin");
const std::string kDomain = env("COBOT_DOMAIN", "97");

using cobot::testing::CommandResult;

CommandResult run(const std::string& command) { return cobot::testing::runCommand(command); }

// Polls `condition` every 100 ms until it holds or `timeout` passes.
bool eventually(std::chrono::milliseconds timeout, const std::function<bool()>& condition) {
  for (const auto until = std::chrono::steady_clock::now() + timeout; std::chrono::steady_clock::now() < until;) {
    if (condition()) return true;
    std::this_thread::sleep_for(100ms);
  }
  return condition();
}

bool alive(int pid) { return pid > 0 && ::kill(pid, 0) == 0; }

// Any process whose command line mentions `text` (the test's own data dir).
std::vector<int> processesMentioning(const std::string& text) {
  std::vector<int> out;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos || std::stoi(name) == ::getpid()) continue;
    std::ifstream in(entry.path() / "cmdline");
    std::stringstream cmdline;
    cmdline << in.rdbuf();
    if (cmdline.str().find(text) != std::string::npos) out.push_back(std::stoi(name));
  }
  return out;
}

class LaunchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cobot_deploy_launch_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    writeFleet("");
    ASSERT_TRUE(fs::exists(kBin + "/cobot-launch")) << "build cobot-launch first";
  }

  void TearDown() override {
    // A failed test must not leave its fleet running.
    if (launcher_ > 0 && ::waitpid(launcher_, nullptr, WNOHANG) == 0) {
      ::kill(launcher_, SIGTERM);
      ::kill(launcher_, SIGTERM);
      std::this_thread::sleep_for(500ms);
      ::kill(launcher_, SIGKILL);
      ::waitpid(launcher_, nullptr, 0);
    }
    fs::remove_all(dir_);
  }

  // A server-only fleet on the test's domain; `dds` adds to its dds section.
  void writeFleet(const std::string& dds) {
    fleet_ = dir_ / "lone.yaml";
    std::ofstream(fleet_) << "name: lone\n"
                          << "data_dir: data\n"
                          << "dds: {domain: " << kDomain << dds << "}\n"
                          << "restart: {backoff_initial_ms: 200, stop_grace_ms: 3000}\n";
  }

  void startLauncher() {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string log = (dir_ / "up.log").string();
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const std::string exe = kBin + "/cobot-launch";
    std::vector<std::string> args{exe, "up", fleet_.string()};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ASSERT_EQ(::posix_spawn(&launcher_, exe.c_str(), &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
  }

  std::optional<json> status() {
    const auto r = run(kBin + "/cobot-launch status " + fleet_.string() + " --json");
    try {
      return json::parse(r.out);
    } catch (const json::exception&) {
      return std::nullopt;
    }
  }

  std::optional<json> process(const std::string& name) {
    auto s = status();
    if (!s || !(*s)["running"].get<bool>() || (*s)["state"].is_null()) return std::nullopt;
    for (const auto& p : (*s)["state"]["processes"])
      if (p["name"] == name) return p;
    return std::nullopt;
  }
  std::optional<json> server() { return process("server"); }

  // `cobot-launch down`, then the launcher gone with exit code 0 and nothing of the fleet left.
  void downLeavesNothing() {
    const auto down = run(kBin + "/cobot-launch down " + fleet_.string());
    EXPECT_EQ(down.code, 0) << down.out;
    int launcher_status = -1;
    ASSERT_TRUE(eventually(15s, [&] { return ::waitpid(launcher_, &launcher_status, WNOHANG) == launcher_; }));
    launcher_ = -1;
    EXPECT_TRUE(WIFEXITED(launcher_status) && WEXITSTATUS(launcher_status) == 0) << upLog();
    EXPECT_THAT(processesMentioning(dir_.string()), ::testing::IsEmpty());
  }

  std::string upLog() const {
    std::ifstream in(dir_ / "up.log");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  fs::path dir_, fleet_;
  pid_t launcher_ = -1;
};

TEST_F(LaunchTest, UpRestartsACrashedServerAndDownStopsEverything) {
  startLauncher();
  std::optional<json> first;
  ASSERT_TRUE(eventually(45s, [&] { return (first = server()) && (*first)["state"] == "running"; }))
      << "server never ready; launcher output:\n"
      << upLog();
  const int first_pid = (*first)["pid"];
  EXPECT_EQ((*first)["restarts"], 0);

  const auto ping = run(kBin + "/cobotctl --timeout 10 --domain " + kDomain + " ping");
  EXPECT_EQ(ping.code, 0) << ping.out;
  EXPECT_THAT(ping.out, HasSubstr("answers on domain " + kDomain));

  ASSERT_EQ(::kill(first_pid, SIGKILL), 0);
  std::optional<json> second;
  ASSERT_TRUE(eventually(
      45s, [&] { return (second = server()) && (*second)["state"] == "running" && (*second)["restarts"] == 1; }))
      << "server not restarted; launcher output:\n"
      << upLog();
  const int second_pid = (*second)["pid"];
  EXPECT_NE(second_pid, first_pid);
  EXPECT_EQ((*second)["last_exit"], "killed by signal 9");
  EXPECT_FALSE(alive(first_pid));

  downLeavesNothing();
  EXPECT_FALSE(alive(second_pid));

  // After down: status says nothing runs, and the logs were prefixed and collected.
  const auto after = run(kBin + "/cobot-launch status " + fleet_.string());
  EXPECT_EQ(after.code, 3) << after.out;
  EXPECT_THAT(after.out, HasSubstr("not running"));
  const std::string log = upLog();
  EXPECT_THAT(log, HasSubstr("server | "));
  EXPECT_THAT(log, HasSubstr("launch | server: exited (killed by signal 9); restart in 0.2 s"));
  EXPECT_THAT(log, HasSubstr("launch | fleet 'lone' is down"));
  EXPECT_GT(fs::file_size(dir_ / "data" / "logs" / "server.log"), 0u);
}

// With a discovery server, cobot-discovery starts first and discovery goes through it: a client
// of it (ROS_DISCOVERY_SERVER) reaches the server, which it could not on its own.
TEST_F(LaunchTest, ADiscoveryServerComesFirstAndCarriesDiscovery) {
  writeFleet(", discovery_server: {}");
  startLauncher();
  ASSERT_TRUE(eventually(45s,
                         [&] {
                           auto s = server();
                           return s && (*s)["state"] == "running";
                         }))
      << "server never ready; launcher output:\n"
      << upLog();
  const auto discovery = process("discovery");
  ASSERT_TRUE(discovery);
  EXPECT_EQ((*discovery)["state"], "running");
  const auto ping =
      run("ROS_DISCOVERY_SERVER=127.0.0.1:11811 " + kBin + "/cobotctl --timeout 10 --domain " + kDomain + " ping");
  EXPECT_EQ(ping.code, 0) << ping.out;
  downLeavesNothing();
  EXPECT_THAT(upLog(), HasSubstr("launch    | discovery: started"));
}

TEST(LaunchCli, ConfigPrintsThePlanAndBadFilesNameTheirLine) {
  const std::string office = COBOT_SOURCE_DIR "/deploy/fleet/office.yaml";
  const auto config = run(kBin + "/cobot-launch config " + office + " --domain 9");
  EXPECT_EQ(config.code, 0) << config.out;
  EXPECT_THAT(config.out, HasSubstr("cobot1: (after sim server)"));
  EXPECT_THAT(config.out, HasSubstr("--robot cobot3@kitchen"));

  const fs::path bad = fs::temp_directory_path() / ("cobot_deploy_bad_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(bad) << "name: bad\nrobots:\n  - id: cobot1\n    start: lobby\n    colour: red\n";
  const auto r = run(kBin + "/cobot-launch up " + bad.string());
  fs::remove(bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr(bad.string() + ":5 (robots[0]): unknown key 'colour'"));
}

}  // namespace
