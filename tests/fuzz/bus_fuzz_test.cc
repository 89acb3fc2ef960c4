// A real cobot-server (--robot cobot1@elevator) and a real cobot-robot (cobot1) on this test's
// domain and the loopback profile, both on a fleet clock this test publishes; then cobot-dds-fuzz
// writes seeded random and mutated samples on every topic the two read (20,000 by default;
// COBOT_BUS_FUZZ_SAMPLES=N for a benchmark). Afterwards both processes must still run, the
// server must answer a ping, the robot must still publish its status, and each process's log must
// show the boundary refusing samples on every topic it reads ("refused a sample on <topic>").
#include "common/dds/convert.h"
#include "common/dds/fleet_client.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "tests/fuzz/bus_topics.h"
#include "tests/testing/process.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <thread>

namespace cobot {
namespace {

using namespace std::chrono_literals;
using Steady = std::chrono::steady_clock;
using testing::binDir;
using testing::ChildProcess;
using testing::TempDir;
using testing::testDomain;

// The fleet time the test's clock starts at: the time the fuzzer's well-formed samples carry.
const TimeMs kEpoch = fuzz::SampleOptions{}.now;

std::uint64_t samples() {
  const char* n = std::getenv("COBOT_BUS_FUZZ_SAMPLES");
  return n && std::atoll(n) > 0 ? static_cast<std::uint64_t>(std::atoll(n)) : 20'000;
}

bool waitFor(const std::function<bool()>& condition, std::chrono::milliseconds limit) {
  const auto deadline = Steady::now() + limit;
  while (!condition()) {
    if (Steady::now() > deadline) return false;
    std::this_thread::sleep_for(50ms);
  }
  return true;
}

// The fleet clock at real time from kEpoch, as the simulator would publish it, every 50 ms.
class Clock {
 public:
  explicit Clock(dds::Node& node)
      : writer_(node.writer<msg::SimClock>(dds::topics::kSimClock, dds::qos::kClock)), thread_([this] { run(); }) {}
  ~Clock() {
    stop_ = true;
    thread_.join();
  }

 private:
  void run() {
    const auto start = Steady::now();
    while (!stop_) {
      msg::SimClock c;
      c.sim_time_ms(kEpoch + std::chrono::duration_cast<std::chrono::milliseconds>(Steady::now() - start).count());
      c.rate(1.0);
      c.paused(false);
      writer_->write(c);
      std::this_thread::sleep_for(50ms);
    }
  }
  std::unique_ptr<dds::Writer<msg::SimClock>> writer_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class BusFuzz : public ::testing::Test {
 protected:
  BusFuzz()
      : dir_("cobot-bus-fuzz"),
        node_(options(), "bus-fuzz-test"),
        clock_(node_),
        server_(binDir() / "cobot-server",
                {"--data-dir", (dir_.path() / "server").string(), "--robot", "cobot1@elevator", "--sim-clock",
                 "--domain", std::to_string(testDomain()), "--profile", "loopback"},
                dir_.path() / "server.log"),
        robot_(binDir() / "cobot-robot",
               {"--id", "cobot1", "--start", "elevator", "--pose-source", "odometry", "--sim-clock", "--data-dir",
                (dir_.path() / "robot").string(), "--domain", std::to_string(testDomain()), "--profile", "loopback"},
               dir_.path() / "robot.log") {}

  static dds::DdsOptions options() {
    dds::DdsOptions o;
    o.domain = testDomain();
    o.profile = "loopback";
    return o;
  }
  std::string logs() { return "\n--- server:\n" + server_.output() + "\n--- robot:\n" + robot_.output(); }

  // Pings until the server answers: its readers may not have matched a new client's writers yet.
  bool serverAnswers(dds::FleetClient& client, std::chrono::milliseconds limit) {
    return waitFor([&] { return client.waitForServer(1s) && client.query({.kind = QueryKind::Ping}, 2s).has_value(); },
                   limit);
  }
  // A few statuses of cobot1 arrive. The reader lives only while the fuzzer does not run: a
  // flood of made-up statuses is for the server's reader, not the test's.
  bool robotPublishes(std::chrono::milliseconds limit) {
    std::atomic<int> count{0};
    auto reader = node_.reader<msg::RobotStatus>(dds::topics::robot("cobot1", dds::topics::kStatus), dds::qos::kStatus,
                                                 [&](const msg::RobotStatus& s) {
                                                   if (s.robot_id() == "cobot1") ++count;
                                                 });
    return waitFor([&] { return count >= 3; }, limit);
  }

  TempDir dir_;
  dds::Node node_;
  Clock clock_;
  ChildProcess server_;
  ChildProcess robot_;
};

TEST_F(BusFuzz, ServerAndRobotSurviveFuzzedSamplesOnEveryTopicTheyRead) {
  dds::FleetClient client(node_, "bus-fuzz-test");
  ASSERT_TRUE(serverAnswers(client, 30s)) << logs();
  ASSERT_TRUE(robotPublishes(30s)) << logs();

  const std::uint64_t n = samples();
  ChildProcess fuzzer(
      binDir() / "cobot-dds-fuzz",
      {"--samples", std::to_string(n), "--seed", "12", "--robot", "cobot1", "--now-ms", std::to_string(kEpoch),
       "--wait-readers", "20", "--domain", std::to_string(testDomain()), "--profile", "loopback"},
      dir_.path() / "fuzz.log");
  // Both must stay up the whole time, not only at the end.
  const auto started = Steady::now();
  std::optional<int> fuzz_exit;
  while (!(fuzz_exit = fuzzer.waitExit(200ms))) {
    ASSERT_TRUE(server_.running()) << "cobot-server died while being fuzzed" << logs() << "\n--- fuzzer:\n"
                                   << fuzzer.output();
    ASSERT_TRUE(robot_.running()) << "cobot-robot died while being fuzzed" << logs() << "\n--- fuzzer:\n"
                                  << fuzzer.output();
    ASSERT_LT(Steady::now() - started, 240s) << "the fuzzer did not finish"
                                             << "\n--- fuzzer:\n"
                                             << fuzzer.output();
  }
  const double seconds = std::chrono::duration<double>(Steady::now() - started).count();
  std::cout << fuzzer.output() << "fuzzing took " << seconds << " s\n";
  ASSERT_EQ(*fuzz_exit, 0) << fuzzer.output();
  EXPECT_NE(fuzzer.output().find("cobot-dds-fuzz: " + std::to_string(n) + " samples"), std::string::npos)
      << fuzzer.output();

  // The fuzzer's last samples drain; then only the real processes write what is checked.
  std::this_thread::sleep_for(1s);
  ASSERT_TRUE(server_.running()) << logs();
  ASSERT_TRUE(robot_.running()) << logs();
  dds::FleetClient after(node_, "bus-fuzz-after");
  EXPECT_TRUE(serverAnswers(after, 20s)) << "the server no longer answers a ping" << logs();
  EXPECT_TRUE(robotPublishes(20s)) << "the robot no longer publishes its status" << logs();

  // Every topic each process reads refused samples at its boundary, and said so.
  const std::string server_log = server_.output(), robot_log = robot_.output();
  for (const auto& topic : fuzz::busTopics({"cobot1"})) {
    const std::string line = "refused a sample on " + topic.name + ": ";
    if (topic.server_reads) {
      EXPECT_NE(server_log.find(line), std::string::npos) << "the server logged no refusal on " << topic.name;
    }
    if (topic.robot_reads) {
      EXPECT_NE(robot_log.find(line), std::string::npos) << "the robot logged no refusal on " << topic.name;
    }
  }

  // And they stop cleanly.
  server_.signal(SIGTERM);
  robot_.signal(SIGTERM);
  EXPECT_EQ(server_.waitExit(10s), 0) << logs();
  EXPECT_EQ(robot_.waitExit(10s), 0) << logs();
}

}  // namespace
}  // namespace cobot
