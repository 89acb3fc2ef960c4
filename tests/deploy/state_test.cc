// The launcher's state file and the status table.
#include "deploy/launcher/state.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace cobot::deploy {
namespace {

using ::testing::HasSubstr;

TEST(State, SnapshotMovesTimesToWallClock) {
  std::vector<ProcessStatus> status{
      {.name = "server", .state = ProcessState::Running, .pid = 42, .restarts = 2, .started_at = 1000},
      {.name = "sim", .state = ProcessState::Backoff, .started_at = 3000, .last_exit = ExitStatus{.code = 1}}};
  const auto processes = snapshot(status, 5000, 1'700'000'005'000);
  ASSERT_EQ(processes.size(), 2u);
  EXPECT_EQ(processes[0].started_at, 1'700'000'001'000);
  EXPECT_EQ(processes[0].state, "running");
  EXPECT_EQ(processes[0].last_exit, "");
  EXPECT_EQ(processes[1].started_at, 0);  // not running: no uptime
  EXPECT_EQ(processes[1].last_exit, "exit code 1");
}

TEST(State, JsonRoundTrip) {
  LauncherState state{.launcher_pid = 7,
                      .fleet = "f.yaml",
                      .name = "office",
                      .domain = 12,
                      .profile = "udp",
                      .updated_at = 99,
                      .processes = {{.name = "server",
                                     .pid = 8,
                                     .state = "running",
                                     .restarts = 1,
                                     .started_at = 50,
                                     .last_exit = "killed by signal 9"}}};
  const auto back = parseState(toJson(state));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->launcher_pid, 7);
  EXPECT_EQ(back->fleet, "f.yaml");
  EXPECT_EQ(back->domain, 12);
  EXPECT_EQ(back->profile, "udp");
  EXPECT_EQ(back->updated_at, 99);
  ASSERT_EQ(back->processes.size(), 1u);
  EXPECT_EQ(back->processes[0].name, "server");
  EXPECT_EQ(back->processes[0].pid, 8);
  EXPECT_EQ(back->processes[0].restarts, 1);
  EXPECT_EQ(back->processes[0].started_at, 50);
  EXPECT_EQ(back->processes[0].last_exit, "killed by signal 9");
  EXPECT_FALSE(parseState("{}"));
  EXPECT_FALSE(parseState("not json"));
}

TEST(State, StatusTable) {
  LauncherState state{
      .launcher_pid = 7,
      .fleet = "f.yaml",
      .name = "office",
      .domain = 12,
      .profile = "loopback",
      .processes = {{.name = "server", .pid = 8, .state = "running", .restarts = 1, .started_at = 1000},
                    {.name = "cobot1", .pid = 0, .state = "backoff", .restarts = 3, .last_exit = "exit code 2"}}};
  const std::string table = formatStatus(state, 1000 + 125'000, true);
  EXPECT_THAT(table, HasSubstr("fleet 'office' (f.yaml) on DDS domain 12, profile loopback: launcher pid 7\n"));
  EXPECT_THAT(table, HasSubstr("PROCESS      PID  STATE     RESTARTS    UPTIME  LAST EXIT\n"));
  EXPECT_THAT(table, HasSubstr("server         8  running          1     2m05s  -\n"));
  EXPECT_THAT(table, HasSubstr("cobot1         -  backoff          3         -  exit code 2\n"));
  EXPECT_THAT(formatStatus(state, 0, false), HasSubstr("(not running; last state shown)"));
}

TEST(State, Uptime) {
  EXPECT_EQ(formatUptime(0), "0s");
  EXPECT_EQ(formatUptime(59'999), "59s");
  EXPECT_EQ(formatUptime(61'000), "1m01s");
  EXPECT_EQ(formatUptime(7'260'000), "2h01m");
  EXPECT_EQ(formatUptime(-5), "0s");
}

}  // namespace
}  // namespace cobot::deploy
