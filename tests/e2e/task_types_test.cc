// Server + sim + two robots: one task of each of the five types, booked in windows with
// `cobotctl book` as a user would, completes in sim time, and the server's database holds the
// events of each (booked, started, completed).
#include "tests/e2e/fleet_harness.h"

#include <regex>

namespace cobot::e2e {
namespace {

// `cobotctl book ARGS`; the id of the task it booked, or nothing (the failure is reported).
std::optional<TaskId> bookWithCobotctl(const std::string& args) {
  const auto r = cobotctl("book " + args);
  std::smatch m;
  if (r.code != 0 || !std::regex_search(r.out, m, std::regex(R"(booked task (\d+) on )"))) {
    ADD_FAILURE() << "cobotctl book " << args << " -> exit " << r.code << ":\n" << r.out;
    return std::nullopt;
  }
  return std::stoll(m[1].str());
}

TEST(EndToEnd, EveryTaskTypeBookedWithCobotctlCompletes) {
  Fleet fleet({.robots = {{"cobot1", "lobby"}, {"cobot2", "7441"}}, .rate = 10});
  ASSERT_TRUE(fleet.ready()) << fleet.logs();

  const std::string owner = " --owner 'Ana Lima' --email ana@example.org";
  const std::string window = owner + " --end +15m";
  // Each cobotctl run takes a wall second or two (tens of fleet seconds at 10x), so the one with
  // a tight window goes first; the others fit around it.
  const std::vector<std::string> bookings{
      "Telepresence --to 'the conference room' --start +2m --end +5m" + owner,
      "GoToLocation --to 7405" + window,
      "DeliverObject --from 'the printer room' --to 7410 --object paper" + window,
      "DeliverMessage --to 7446 --message 'Lunch is ready.'" + window,
      "MultiObjectDeliver --stop 'pickup:the kitchen:cups' --stop 'dropoff:7444:cups'" + window,
  };
  std::vector<TaskId> ids;
  for (const auto& args : bookings)
    if (auto id = bookWithCobotctl(args)) ids.push_back(*id);
  ASSERT_EQ(ids.size(), bookings.size()) << fleet.logs();

  const bool all_finished = fleet.until(
      [&] {
        const auto tasks = fleet.tasks();
        return tasks.size() == ids.size() &&
               std::all_of(tasks.begin(), tasks.end(), [](const Task& t) { return isTerminal(t.status); });
      },
      fleet.simNow() + 15 * kMinuteMs, 150s);
  EXPECT_TRUE(all_finished) << fleet.logs();
  fleet.sim().signal(SIGTERM);
  EXPECT_EQ(fleet.sim().waitExit(20s), 0) << fleet.logs();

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
  if (HasFailure()) std::cout << fleet.logs();
}

}  // namespace
}  // namespace cobot::e2e
