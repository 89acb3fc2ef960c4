// The supervision state machine with fake processes: start order, readiness, back-off as values,
// restart policies, readiness timeouts and the SIGTERM-then-SIGKILL stop.
#include "deploy/launcher/supervisor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <tuple>

namespace cobot::deploy {
namespace {

using ::testing::ElementsAre;
using Signal = ProcessControl::Signal;

// Records what the supervisor asks for; pids count up from 100.
class FakeControl final : public ProcessControl {
 public:
  std::optional<int> spawn(const ProcessSpec& spec) override {
    if (failing.count(spec.name)) return std::nullopt;
    spawned.push_back(spec.name);
    pids[spec.name] = next_pid;
    return next_pid++;
  }
  void signal(int pid, Signal s) override { signals.emplace_back(pid, s); }

  std::vector<std::string> spawned;
  std::map<std::string, int> pids;  // the latest pid of each
  std::vector<std::pair<int, Signal>> signals;
  std::set<std::string> failing;
  int next_pid = 100;
};

std::vector<ProcessSpec> fleetSpecs() {
  return {{.name = "server", .argv = {"cobot-server"}, .readiness = Readiness::ServerPing},
          {.name = "sim", .argv = {"cobot-sim"}, .after = {"server"}, .readiness = Readiness::SimClock},
          {.name = "cobot1", .argv = {"cobot-robot"}, .after = {"server", "sim"}, .readiness = Readiness::RobotStatus},
          {.name = "cobot2", .argv = {"cobot-robot"}, .after = {"server", "sim"}, .readiness = Readiness::RobotStatus}};
}

RestartOptions options() {
  RestartOptions o;
  o.backoff_initial = 500;
  o.backoff_max = 4000;
  o.stable_after = 10'000;
  o.ready_timeout = 20'000;
  o.stop_grace = 3000;
  return o;
}

const ProcessStatus& of(const Supervisor& s, const std::string& name) {
  for (const auto& p : s.status())
    if (p.name == name) return p;
  throw std::logic_error("no process " + name);
}

constexpr ExitStatus kCrash{.code = 0, .signal = 9};
constexpr ExitStatus kClean{};

TEST(Backoff, DoublesFromInitialUpToTheMaximum) {
  const auto o = options();
  EXPECT_EQ(backoffDelay(1, o), 500);
  EXPECT_EQ(backoffDelay(2, o), 1000);
  EXPECT_EQ(backoffDelay(3, o), 2000);
  EXPECT_EQ(backoffDelay(4, o), 4000);
  EXPECT_EQ(backoffDelay(5, o), 4000);
  EXPECT_EQ(backoffDelay(1000, o), 4000);
}

TEST(Supervisor, StartsEachProcessOnceTheOnesBeforeAreReady) {
  FakeControl control;
  Supervisor s(fleetSpecs(), options(), control);
  s.tick(0);
  EXPECT_THAT(control.spawned, ElementsAre("server"));
  EXPECT_EQ(of(s, "server").state, ProcessState::Starting);
  EXPECT_EQ(of(s, "sim").state, ProcessState::Waiting);
  s.tick(300);
  EXPECT_THAT(control.spawned, ElementsAre("server"));
  s.ready("server", 400);
  EXPECT_EQ(of(s, "server").state, ProcessState::Running);
  s.tick(400);
  EXPECT_THAT(control.spawned, ElementsAre("server", "sim"));
  s.ready("sim", 600);
  s.tick(600);
  EXPECT_THAT(control.spawned, ElementsAre("server", "sim", "cobot1", "cobot2"));
  EXPECT_EQ(of(s, "cobot1").pid, 102);
  EXPECT_FALSE(s.finished());
}

TEST(Supervisor, ACrashRestartsAfterADoublingBackoff) {
  FakeControl control;
  Supervisor s({fleetSpecs()[0]}, options(), control);
  s.tick(0);
  s.ready("server", 100);
  s.exited(100, kCrash, 1000);
  EXPECT_EQ(of(s, "server").state, ProcessState::Backoff);
  EXPECT_EQ(of(s, "server").restart_at, 1500);
  EXPECT_EQ(of(s, "server").pid, 0);
  EXPECT_EQ(s.tick(1000), 1500);  // the next thing due
  s.tick(1499);
  EXPECT_EQ(control.spawned.size(), 1u);
  s.tick(1500);
  EXPECT_EQ(control.spawned.size(), 2u);
  EXPECT_EQ(of(s, "server").restarts, 1);
  EXPECT_EQ(of(s, "server").state, ProcessState::Starting);

  // It crashes again before it settled: twice the delay, then four times, then the cap.
  s.exited(101, ExitStatus{.code = 1}, 2000);
  EXPECT_EQ(of(s, "server").restart_at, 3000);
  s.tick(3000);
  s.exited(102, kCrash, 3100);
  EXPECT_EQ(of(s, "server").restart_at, 5100);
  s.tick(5100);
  s.exited(103, kCrash, 5200);
  EXPECT_EQ(of(s, "server").restart_at, 9200);
  s.tick(9200);
  s.exited(104, kCrash, 9300);
  EXPECT_EQ(of(s, "server").restart_at, 13300);
  EXPECT_EQ(of(s, "server").last_exit->signal, 9);
}

TEST(Supervisor, ARunThatLastedResetsTheBackoff) {
  FakeControl control;
  Supervisor s({fleetSpecs()[0]}, options(), control);
  s.tick(0);
  s.exited(100, kCrash, 100);
  s.tick(600);
  s.exited(101, kCrash, 700);
  EXPECT_EQ(of(s, "server").restart_at, 1700);  // second crash in a row: 1 s
  s.tick(1700);
  s.exited(102, kCrash, 1700 + 10'000);  // up for stable_after
  EXPECT_EQ(of(s, "server").restart_at, 1700 + 10'000 + 500);
}

TEST(Supervisor, RestartPolicies) {
  for (auto [policy, exit, restarts] : {std::tuple{RestartOptions::Policy::OnFailure, kClean, false},
                                        std::tuple{RestartOptions::Policy::OnFailure, kCrash, true},
                                        std::tuple{RestartOptions::Policy::Always, kClean, true},
                                        std::tuple{RestartOptions::Policy::Never, kCrash, false}}) {
    FakeControl control;
    auto o = options();
    o.policy = policy;
    Supervisor s({fleetSpecs()[0]}, o, control);
    s.tick(0);
    s.exited(100, exit, 50);
    EXPECT_EQ(of(s, "server").state, restarts ? ProcessState::Backoff : ProcessState::Exited);
    EXPECT_EQ(s.finished(), !restarts);  // nothing left to run
  }
}

TEST(Supervisor, DependentsKeepRunningWhileADependencyRestarts) {
  FakeControl control;
  Supervisor s(fleetSpecs(), options(), control);
  s.tick(0);
  s.ready("server", 0);
  s.tick(0);
  s.ready("sim", 0);
  s.tick(0);
  s.exited(control.pids["server"], kCrash, 100);
  EXPECT_EQ(of(s, "cobot1").state, ProcessState::Starting);
  EXPECT_TRUE(control.signals.empty());
  s.tick(600);
  EXPECT_EQ(control.spawned.back(), "server");
}

TEST(Supervisor, NotReadyInTimeIsStoppedAndRestarted) {
  FakeControl control;
  Supervisor s({fleetSpecs()[0]}, options(), control);
  EXPECT_EQ(s.tick(0), 1000);
  s.tick(19'999);
  EXPECT_TRUE(control.signals.empty());
  s.tick(20'000);
  EXPECT_THAT(control.signals, ElementsAre(std::pair{100, Signal::Terminate}));
  EXPECT_EQ(of(s, "server").state, ProcessState::Stopping);
  s.exited(100, ExitStatus{.code = 0, .signal = 15}, 20'100);
  EXPECT_EQ(of(s, "server").state, ProcessState::Backoff);  // even though SIGTERM ended it cleanly
  EXPECT_EQ(of(s, "server").restart_at, 20'600);
}

TEST(Supervisor, StopTerminatesThenKillsAfterTheGrace) {
  FakeControl control;
  Supervisor s(fleetSpecs(), options(), control);
  s.tick(0);
  s.ready("server", 0);
  s.tick(0);  // sim starting; robots still waiting
  s.stop(1000);
  EXPECT_TRUE(s.stopping());
  EXPECT_THAT(control.signals, ElementsAre(std::pair{100, Signal::Terminate}, std::pair{101, Signal::Terminate}));
  EXPECT_EQ(of(s, "cobot1").state, ProcessState::Stopped);  // never started
  s.exited(100, kClean, 1200);
  EXPECT_EQ(of(s, "server").state, ProcessState::Stopped);
  EXPECT_EQ(s.tick(1200), 2200);  // the tick cap, then the kill deadline at 4000
  s.tick(3999);
  EXPECT_EQ(control.signals.size(), 2u);
  s.tick(4000);
  EXPECT_EQ(control.signals.back(), (std::pair{101, Signal::Kill}));
  s.tick(5000);
  EXPECT_EQ(control.signals.size(), 3u);  // one SIGKILL only
  EXPECT_FALSE(s.finished());
  s.exited(101, kCrash, 5100);
  EXPECT_EQ(of(s, "sim").state, ProcessState::Stopped);  // not restarted while stopping
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(control.spawned.size(), 2u);
}

TEST(Supervisor, ASecondStopKillsAtOnce) {
  FakeControl control;
  Supervisor s({fleetSpecs()[0]}, options(), control);
  s.tick(0);
  s.stop(10);
  s.stop(20);
  EXPECT_THAT(control.signals, ElementsAre(std::pair{100, Signal::Terminate}, std::pair{100, Signal::Kill}));
}

TEST(Supervisor, StopDuringBackoffDoesNotRestart) {
  FakeControl control;
  Supervisor s({fleetSpecs()[0]}, options(), control);
  s.tick(0);
  s.exited(100, kCrash, 10);
  s.stop(20);
  s.tick(10'000);
  EXPECT_EQ(control.spawned.size(), 1u);
  EXPECT_TRUE(s.finished());
}

TEST(Supervisor, AProcessThatCannotStartBacksOff) {
  FakeControl control;
  control.failing.insert("server");
  Supervisor s({fleetSpecs()[0]}, options(), control);
  s.tick(0);
  EXPECT_EQ(of(s, "server").state, ProcessState::Backoff);
  EXPECT_EQ(of(s, "server").restart_at, 500);
  control.failing.clear();
  s.tick(500);
  EXPECT_EQ(of(s, "server").state, ProcessState::Starting);
  EXPECT_EQ(of(s, "server").restarts, 1);
}

TEST(Supervisor, UnknownPidsAndLateReadinessAreIgnored) {
  FakeControl control;
  Supervisor s({fleetSpecs()[0]}, options(), control);
  s.tick(0);
  s.exited(999, kCrash, 5);
  EXPECT_EQ(of(s, "server").state, ProcessState::Starting);
  s.exited(100, kCrash, 10);
  s.ready("server", 20);  // a probe answering for the dead run
  EXPECT_EQ(of(s, "server").state, ProcessState::Backoff);
}

TEST(Supervisor, EventsTellWhatHappened) {
  FakeControl control;
  Supervisor s({fleetSpecs()[0]}, options(), control);
  s.tick(0);
  s.ready("server", 1500);
  s.exited(100, ExitStatus{.code = 3}, 2000);
  std::vector<std::string> texts;
  for (const auto& e : s.takeEvents()) texts.push_back(e.process + ": " + e.text);
  EXPECT_THAT(texts, ElementsAre("server: started (pid 100)", "server: ready after 1.5 s",
                                 "server: exited (exit code 3); restart in 0.5 s"));
  EXPECT_TRUE(s.takeEvents().empty());
}

TEST(Supervisor, RejectsADependencyThatIsNotListedBefore) {
  FakeControl control;
  auto specs = fleetSpecs();
  std::swap(specs[0], specs[1]);
  EXPECT_THROW(Supervisor(specs, options(), control), std::invalid_argument);
}

}  // namespace
}  // namespace cobot::deploy
