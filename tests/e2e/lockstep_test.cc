// The simulator waits for its robots (sim/world/lockstep.h), so a run does what it does whatever
// the machine's load: one scenario run twice, the second time with every core kept busy by the
// test, gives the same task events in the same order, at the same fleet times within a second,
// with the robot at the same places then (its ground truth) and the same distance driven, and
// the same words from the robot. (Not the same poses to the millimetre: the lockstep is on the
// robots' control ticks; the server and the dialog still answer in wall time.)
#include "tests/e2e/fleet_harness.h"

#include <algorithm>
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
  - at: 20s
    press_speak: {robot: cobot2, person: ana}
  - at: +2s
    say: {robot: cobot2, person: ana, text: "What are you doing?"}
  - at: +3s
    say: {robot: cobot2, person: ana, text: "No, thank you."}
  # Once the trip is under way (its schedule reaches the robot in wall time, which the lockstep
  # does not pace: booked one second after it, as before, the notice was sometimes planned first).
  - at: 30s
    book: {label: notice, type: DeliverMessage, destination: "7441", message: The visitors are here.,
           owner: Brian Coltin, mode: after_current, robot: cobot2, window: {end: "+10m"}}
expect:
  - task_completes: {label: trip, by: 4m}
  - task_completes: {label: notice, by: 5m}
)";

constexpr const char* kRobot = "cobot2";  // the scenario's robot
// How far apart the two runs' poses may be. The lockstep is on the robot's control ticks, while
// the server's replies and the dialog's steps take wall time (see the event times below), so
// where the robot stops and turns can move a little under load. Measured on a 2-core
// machine over 10 quiet/loaded pairs (another build running meanwhile): the poses at the events
// within 0.03 m, the distance within 0.05 m of 110 m (0.04 %); free-running (cobot-sim
// --free-running in the loaded run) the same load gave up to 0.08 m and 1.1 %, when it did not
// already change the events' times or what happened. The bounds keep a margin of 3 and 6.
constexpr double kPoseTolerance = 0.1;       // m, between the robot's poses at the same event
constexpr double kDrivenTolerance = 0.0025;  // of the distance driven in the quiet run

struct Outcome {
  std::vector<std::string> events;  // "task 1 started", ... (no progress reports)
  std::vector<TimeMs> event_times;  // their fleet times
  std::vector<Pose2> event_poses;   // where the simulator had the robot then
  double driven = 0;                // m, the robot's ground-truth track over the run
  std::vector<std::string> words;   // what the robot said, in order
};

// The robot's ground truth at fleet time `t`: the latest sample at or before it (the first one
// for a time before every sample). `track` is in stamp order and not empty.
Pose2 poseAt(const std::vector<sim::GroundTruth>& track, TimeMs t) {
  const auto after = std::upper_bound(track.begin(), track.end(), t,
                                      [](TimeMs at, const sim::GroundTruth& g) { return at < g.stamp; });
  return (after == track.begin() ? *after : *std::prev(after)).pose;
}

double trackLength(const std::vector<sim::GroundTruth>& track) {
  double sum = 0;
  for (std::size_t i = 1; i < track.size(); ++i)
    sum += (track[i].pose.position() - track[i - 1].pose.position()).norm();
  return sum;
}

Outcome run() {
  Fleet fleet({.robots = {{kRobot, "7441"}}, .rate = 20, .scenario = kScenario});
  EXPECT_EQ(fleet.sim().waitExit(180s), 0) << fleet.logs();
  std::vector<sim::GroundTruth> track;
  for (const auto& g : fleet.truths())
    if (g.robot_id == kRobot) track.push_back(g);
  std::stable_sort(track.begin(), track.end(), [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
  Outcome out;
  if (track.empty()) {
    ADD_FAILURE() << "no ground truth of " << kRobot << "\n" << fleet.logs();
    return out;
  }
  for (const auto& e : fleet.events())
    if (e.kind != TaskEventKind::ActionProgress) {
      out.events.push_back("task " + std::to_string(e.task_id) + " " + std::string(toString(e.kind)));
      out.event_times.push_back(e.stamp);
      out.event_poses.push_back(poseAt(track, e.stamp));
    }
  out.driven = trackLength(track);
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
  for (std::size_t i = 0; i < quiet.event_times.size(); ++i) {
    EXPECT_NEAR(static_cast<double>(loaded.event_times[i]), static_cast<double>(quiet.event_times[i]), 1000.0)
        << quiet.events[i];
    EXPECT_LT((loaded.event_poses[i].position() - quiet.event_poses[i].position()).norm(), kPoseTolerance)
        << quiet.events[i];
  }
  EXPECT_NEAR(loaded.driven, quiet.driven, kDrivenTolerance * quiet.driven);
  EXPECT_EQ(loaded.words, quiet.words);
}

}  // namespace
}  // namespace cobot::e2e
