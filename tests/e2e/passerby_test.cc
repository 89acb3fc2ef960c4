// A passer-by stepping in front of a robot on its way stops it: it reports Blocked and holds
// still while they stand there, then goes on and completes its task once they leave.
#include "tests/e2e/fleet_harness.h"

#include <spdlog/fmt/fmt.h>

namespace cobot::e2e {
namespace {

TEST(EndToEnd, PasserbyInFrontStopsTheRobotUntilTheyLeave) {
  Fleet fleet({.robots = {{"cobot1", "lobby"}, {"cobot2", "7441"}}, .rate = 10, .scenario = R"(
name: passerby
duration: 6m
people:
  - {id: ana, place: "7407"}
actions:
  - at: 0
    book: {label: trip, type: GoToLocation, destination: "7401", owner: Ana Lima, mode: after_current,
           robot: cobot1, window: {end: "+6m"}}
  - at: 20s
    step_in_front: {person: ana, robot: cobot1}
  - at: +25s
    leave: {person: ana, place: lobby}
expect:
  - task_completes: {label: trip, by: 5m}
  - reaches_place: {robot: cobot1, place: "7401", by: 5m}
)"});
  ASSERT_EQ(fleet.sim().waitExit(120s), 0) << fleet.logs();

  // The longest run of consecutive Blocked statuses of cobot1; its mode changes as a trace.
  std::vector<RobotStatus> run, longest;
  std::string trace;
  std::optional<RobotMode> mode;
  for (const auto& s : fleet.statuses()) {
    if (s.robot != "cobot1") continue;
    if (s.mode != mode)
      trace += fmt::format("{:.1f}s {} ({:.2f}, {:.2f})\n", (s.stamp - testing::kFleetEpoch) / 1000.0, toString(s.mode),
                           s.pose.x, s.pose.y);
    mode = s.mode;
    if (s.mode == RobotMode::Blocked) {
      run.push_back(s);
      if (run.size() > longest.size()) longest = run;
    } else {
      run.clear();
    }
  }
  ASSERT_GE(longest.size(), 2u) << "never blocked\n" << trace << fleet.logs();
  // The person stands there for 25 s; once braked, the robot holds still while blocked.
  const TimeMs blocked_for = longest.back().stamp - longest.front().stamp;
  // It stops for her; it may then find a way past her (its path bends away from her) before
  // the replan wait, so the stop itself is what is asserted, not its length.
  EXPECT_GE(blocked_for, 500) << trace;
  const Vec2 held = longest[longest.size() / 2].pose.position();
  for (std::size_t i = longest.size() / 2; i < longest.size(); ++i)
    EXPECT_LT((longest[i].pose.position() - held).norm(), 0.1) << "moved while blocked";

  const auto tasks = fleet.tasks();
  ASSERT_EQ(tasks.size(), 1u);
  EXPECT_EQ(tasks[0].status, TaskStatus::Completed);
  EXPECT_EQ(tasks[0].robot, "cobot1");
}

}  // namespace
}  // namespace cobot::e2e
