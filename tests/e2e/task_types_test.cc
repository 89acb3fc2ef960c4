// Server + sim + two robots: one task of each of the five types, booked in windows, completes
// in sim time, and the server's database holds the events of each (booked, started, completed).
#include "tests/e2e/fleet_harness.h"

namespace cobot::e2e {
namespace {

TEST(EndToEnd, EveryTaskTypeCompletes) {
  Fleet fleet({.robots = {{"cobot1", "lobby"}, {"cobot2", "7441"}}, .rate = 10, .scenario = R"(
name: five_types
duration: 16m
actions:
  - at: 0
    book: {label: go, type: GoToLocation, destination: "7405", owner: Ana Lima, window: {end: "+15m"}}
  - at: +0s
    book: {label: deliver, type: DeliverObject, start: the printer room, destination: "7410", object: paper,
           owner: Ana Lima, window: {end: "+15m"}}
  - at: +0s
    book: {label: message, type: DeliverMessage, destination: "7446", message: Lunch is ready.,
           owner: Ana Lima, window: {end: "+15m"}}
  - at: +0s
    book: {label: call, type: Telepresence, destination: the conference room, owner: Ana Lima,
           window: {start: "+1m", end: "+4m"}}
  - at: +0s
    book:
      label: round
      type: MultiObjectDeliver
      owner: Ana Lima
      window: {end: "+15m"}
      stops:
        - {place: the kitchen, action: pickup, object: cups}
        - {place: "7444", action: dropoff, object: cups}
expect:
  - task_completes: {label: go, by: 15m}
  - task_completes: {label: deliver, by: 15m}
  - task_completes: {label: message, by: 15m}
  - task_completes: {label: call, by: 15m}
  - task_completes: {label: round, by: 15m}
)"});
  ASSERT_EQ(fleet.sim().waitExit(150s), 0) << fleet.logs();

  const auto tasks = fleet.tasks();
  ASSERT_EQ(tasks.size(), 5u) << fleet.logs();
  std::set<TaskType> types;
  for (const auto& t : tasks) {
    types.insert(t.type);
    EXPECT_EQ(t.status, TaskStatus::Completed) << toString(t.type);
    const auto log = kinds(fleet.storedEvents(t.id));
    ASSERT_FALSE(log.empty());
    EXPECT_EQ(log.front(), "booked") << toString(t.type);
    EXPECT_EQ(log.back(), "completed") << toString(t.type);
    EXPECT_NE(std::find(log.begin(), log.end(), "started"), log.end()) << toString(t.type);
  }
  EXPECT_EQ(types.size(), 5u);
  EXPECT_TRUE(std::filesystem::exists(fleet.picture()));
}

}  // namespace
}  // namespace cobot::e2e
