// A robot process killed with SIGKILL mid-task is started again; the new process picks its
// schedule up and completes the task. The server keeps a silent robot's tasks for a grace
// period (generous here: at 15x a process start of a wall second is 15 s of fleet time).
#include "tests/e2e/fleet_harness.h"
#include "tests/testing/scoped_env.h"

namespace cobot::e2e {
namespace {

TEST(EndToEnd, KilledRobotRestartsAndCompletesItsTask) {
  // No shared memory with the process that is killed (deploy/dds/profiles.xml, loopback_udp).
  const testing::ScopedEnv no_shared_memory("COBOT_DDS_PROFILE", "loopback_udp");
  Fleet fleet({.robots = {{"cobot2", "7441"}},
               .rate = 10,
               .scenario = R"(
name: restart
duration: 6m
actions:
  - at: 0
    book: {label: trip, type: GoToLocation, destination: "7431", owner: Ana Lima, mode: after_current,
           robot: cobot2, window: {end: "+6m"}}
  - at: 40s
    stop_robot: cobot2
  - at: +20s
    restart_robot: cobot2
expect:
  - task_completes: {label: trip, by: 5m}
  - reaches_place: {robot: cobot2, place: "7431", by: 5m}
)",
               .server_args = {"--robot-lost-grace", "120"}});
  ASSERT_EQ(fleet.sim().waitExit(120s), 0) << fleet.logs();

  const auto tasks = fleet.tasks();
  ASSERT_EQ(tasks.size(), 1u);
  EXPECT_EQ(tasks[0].status, TaskStatus::Completed);
  EXPECT_EQ(tasks[0].robot, "cobot2");

  // The process was really gone (no status for most of the 20 s) and the new one reported the
  // same task under way. (Whether the old one had started it depends on the machine's load.)
  std::optional<RobotStatus> before_gap, after_gap;
  std::optional<RobotStatus> last;
  // The longest silence is the one between the kill and the new process (a loaded machine
  // may pause a process for shorter spells too).
  TimeMs longest = 10 * kSecondMs;
  for (const auto& s : fleet.statuses()) {
    if (s.robot != "cobot2") continue;
    if (last && s.stamp - last->stamp > longest) longest = s.stamp - last->stamp, before_gap = last, after_gap = s;
    last = s;
  }
  ASSERT_TRUE(before_gap) << "no gap in cobot2's status";
  bool resumed = false;
  for (const auto& s : fleet.statuses())
    resumed = resumed || (s.robot == "cobot2" && s.stamp >= after_gap->stamp && s.current_task == tasks[0].id &&
                          s.mode == RobotMode::Executing);
  EXPECT_TRUE(resumed);
  const auto log = kinds(fleet.storedEvents(tasks[0].id));
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back(), "completed");
}

}  // namespace
}  // namespace cobot::e2e
