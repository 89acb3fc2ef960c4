// The simulator waits for its robots (sim/world/lockstep.h), so a run does what it does whatever
// the machine's load: one scenario run twice, the second time with every core kept busy by the
// test, gives the same task events in the same order, at the same fleet times within a second,
// and the same words from the robot. (Not the same poses to the millimetre: the lockstep is on
// the robots' control ticks; the server and the dialog still answer in wall time.)
#include "tests/e2e/fleet_harness.h"

#include <atomic>
#include <thread>

namespace cobot::e2e {
namespace {

constexpr const char* kScenario = R"(
name: same-under-load
seed: 3
duration: 5m
people:
  - id: ana
    place: "7407"
actions:
  - at: 0
    book: {label: trip, type: GoToLocation, destination: "7431", owner: Ana Lima, mode: after_current,
           robot: cobot2, window: {end: "+8m"}}
  - at: +1s
    book: {label: notice, type: DeliverMessage, destination: "7441", message: The visitors are here.,
           owner: Brian Coltin, mode: after_current, robot: cobot2, window: {end: "+10m"}}
  - at: 20s
    press_speak: {robot: cobot2, person: ana}
  - at: +2s
    say: {robot: cobot2, person: ana, text: "What are you doing?"}
  - at: +3s
    say: {robot: cobot2, person: ana, text: "No, thank you."}
expect:
  - task_completes: {label: trip, by: 4m}
  - task_completes: {label: notice, by: 5m}
)";

struct Outcome {
  std::vector<std::string> events;  // "task 1 started", ... (no progress reports)
  std::vector<TimeMs> event_times;  // their fleet times
  std::vector<std::string> words;   // what the robot said, in order
};

Outcome run() {
  Fleet fleet({.robots = {{"cobot2", "7441"}}, .rate = 20, .scenario = kScenario});
  EXPECT_EQ(fleet.sim().waitExit(180s), 0) << fleet.logs();
  Outcome out;
  for (const auto& e : fleet.events())
    if (e.kind != TaskEventKind::ActionProgress)
    {
      out.events.push_back("task " + std::to_string(e.task_id) + " " + std::string(toString(e.kind)));
      out.event_times.push_back(e.stamp);
    }
  for (const auto& w : fleet.words())
    if (!w.text.empty()) out.words.push_back(w.text);
  return out;
}

TEST(EndToEnd, ARunOnABusyMachineDoesWhatAQuietRunDoes) {
  const Outcome quiet = run();
  ASSERT_FALSE(quiet.events.empty());
  ASSERT_FALSE(quiet.words.empty());

  std::atomic<bool> stop{false};
  std::vector<std::thread> busy;
  for (unsigned i = 0; i < 2 * std::max(2u, std::thread::hardware_concurrency()); ++i)
    busy.emplace_back([&] {
      volatile std::uint64_t x = 0;
      while (!stop) x = x + 1;
    });
  const Outcome loaded = run();
  stop = true;
  for (auto& t : busy) t.join();

  EXPECT_EQ(loaded.events, quiet.events);
  // Within a second of fleet time over minutes: the server's replies and the dialog's steps
  // still take wall time (at 20x, 20 ms of it is 0.4 s of fleet time). Free-running, this load
  // made the robot seconds late (or changed what happened).
  ASSERT_EQ(loaded.event_times.size(), quiet.event_times.size());
  for (std::size_t i = 0; i < quiet.event_times.size(); ++i)
    EXPECT_NEAR(static_cast<double>(loaded.event_times[i]), static_cast<double>(quiet.event_times[i]), 1000.0)
        << quiet.events[i];
  EXPECT_EQ(loaded.words, quiet.words);
}

}  // namespace
}  // namespace cobot::e2e
