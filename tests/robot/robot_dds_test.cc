// A real cobot-server and a real cobot-robot over DDS, with a fake base in this test: it
// publishes the fleet clock (20x real time), integrates the robot's velocity commands into
// odometry and publishes empty laser scans. A GoToLocation booked with FleetClient must be
// completed in the server's database, with the base at the destination.
#include "common/dds/convert.h"
#include "common/dds/fleet_client.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "common/map.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

extern char** environ;

namespace cobot {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

constexpr TimeMs kEpoch = 1'767'225'600'000;  // 2026-01-01T00:00:00Z: the sim's start

std::string binDir() {
  const char* dir = std::getenv("COBOT_BIN_DIR");
  return dir ? dir : COBOT_BINARY_DIR "/bin";
}

int domain() {
  const char* d = std::getenv("COBOT_DOMAIN");
  return d ? std::atoi(d) : 42;
}

// A child process with its output in a file; terminated (then killed) when destroyed.
class Process {
 public:
  Process(const std::string& program, std::vector<std::string> args, const fs::path& log) : log_(log) {
    args.insert(args.begin(), program);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (posix_spawn(&pid_, program.c_str(), &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Process() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    for (int i = 0; i < 50; ++i) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(100ms);
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  bool running() const { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }
  std::string output() const {
    std::ifstream in(log_);
    return {std::istreambuf_iterator<char>(in), {}};
  }

 private:
  pid_t pid_ = -1;
  fs::path log_;
};

// The simulator's part, minimally: clock, odometry from the commands, scans with no returns.
class FakeBase {
 public:
  FakeBase(dds::Node& node, std::string robot, Pose2 start) : robot_(std::move(robot)), pose_(start), start_(start) {
    clock_ = node.writer<msg::SimClock>(dds::topics::kSimClock, dds::qos::kClock);
    odometry_ = node.writer<msg::Odometry>(dds::topics::kOdometry, dds::qos::kStream);
    scans_ = node.writer<msg::LaserScan>(dds::topics::kLaserScan, dds::qos::kStream);
    commands_ = node.reader<msg::VelocityCommand>(dds::topics::kVelocityCommand, dds::qos::kStream,
        [this](const msg::VelocityCommand& c) {
          if (c.robot_id().to_string() != robot_) return;
          std::lock_guard lock(mutex_);
          command_ = {c.vx(), c.vy(), c.omega()};
          ++commands_seen_;
        });
    thread_ = std::thread([this] { run(); });
  }
  ~FakeBase() {
    stop_ = true;
    thread_.join();
  }
  TimeMs now() const { return now_; }
  Pose2 pose() const {
    std::lock_guard lock(mutex_);
    return pose_;
  }
  int commandsSeen() const {
    std::lock_guard lock(mutex_);
    return commands_seen_;
  }

 private:
  void run() {
    constexpr TimeMs kStep = 50;
    while (!stop_) {
      const TimeMs now = now_ += kStep;
      msg::SimClock c;
      c.sim_time_ms(now);
      c.rate(20.0);
      c.paused(false);
      clock_->write(c);
      Pose2 p;
      {
        std::lock_guard lock(mutex_);
        const double dt = kStep / 1000.0, cs = std::cos(pose_.theta), sn = std::sin(pose_.theta);
        pose_ = {pose_.x + (cs * command_.x() - sn * command_.y()) * dt,
                 pose_.y + (sn * command_.x() + cs * command_.y()) * dt, normalizeAngle(pose_.theta + command_.z() * dt)};
        p = pose_;
      }
      msg::Odometry o;  // in a frame of its own: where the base started is its origin
      o.robot_id() = robot_;
      o.stamp_ms(now);
      dds::convert(between(start_, p), o.pose());
      odometry_->write(o);
      if (now % 100 == 0) {
        msg::LaserScan s;
        s.robot_id() = robot_;
        s.stamp_ms(now);
        s.angle_min(static_cast<float>(-M_PI / 2));
        s.angle_increment(static_cast<float>(M_PI / 180));
        s.range_min(0.05f);
        s.range_max(10.0f);
        s.ranges(std::vector<float>(181, 10.0f));
        scans_->write(s);
      }
      std::this_thread::sleep_for(2500us);  // 50 ms of sim time: 20x real time
    }
  }

  std::string robot_;
  mutable std::mutex mutex_;
  Pose2 pose_;
  Pose2 start_;
  Eigen::Vector3d command_ = Eigen::Vector3d::Zero();
  int commands_seen_ = 0;
  std::atomic<TimeMs> now_{kEpoch};
  std::atomic<bool> stop_{false};
  std::unique_ptr<dds::Writer<msg::SimClock>> clock_;
  std::unique_ptr<dds::Writer<msg::Odometry>> odometry_;
  std::unique_ptr<dds::Writer<msg::LaserScan>> scans_;
  std::unique_ptr<dds::Reader<msg::VelocityCommand>> commands_;
  std::thread thread_;
};

TEST(RobotOverDds, ABookedGoToLocationIsCarriedOutAndCompletedInTheServer) {
  const fs::path dir = fs::temp_directory_path() / ("cobot-robot-dds-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string d = std::to_string(domain());

  auto loaded = loadMap(defaultMapPath());
  ASSERT_TRUE(std::holds_alternative<Map>(loaded));
  const Map& map = std::get<Map>(loaded);
  const Pose2 start = map.findPlace("elevator")->pose;
  const Pose2 goal = map.findPlace("7415")->pose;

  dds::DdsOptions options;
  options.domain = domain();
  dds::Node node(options, "robot-dds-test");
  FakeBase base(node, "cobot1", start);

  Process server(binDir() + "/cobot-server",
                 {"--data-dir", (dir / "server").string(), "--robot", "cobot1@elevator", "--sim-clock", "--domain", d},
                 dir / "server.log");
  Process robot(binDir() + "/cobot-robot",
                {"--id", "cobot1", "--start", "elevator", "--pose-source", "odometry", "--sim-clock", "--data-dir",
                 (dir / "robot").string(), "--domain", d},
                dir / "robot.log");

  dds::FleetClient client(node, "robot-dds-test");
  ASSERT_TRUE(client.waitForServer(20s)) << server.output();

  // The robot is in the fleet once the server has heard its status; then book.
  Task task;
  task.type = TaskType::GoToLocation;
  task.destination = "7415";
  task.owner_name = "Ann";
  task.window_start = base.now();
  task.window_end = base.now() + kHourMs;
  BookingRequest request;
  request.task = task;
  const auto reply = client.book(request, 5s);
  ASSERT_TRUE(reply) << server.output();
  ASSERT_EQ(reply->status, ReplyStatus::Success) << reply->reason;
  EXPECT_EQ(reply->robot, "cobot1");

  // Wait on sim time (the task takes well under 2 sim minutes), bounded by a wall timeout.
  std::optional<Task> done;
  const auto wall_deadline = std::chrono::steady_clock::now() + 40s;
  const TimeMs sim_deadline = base.now() + 5 * kMinuteMs;
  while (!done && base.now() < sim_deadline && std::chrono::steady_clock::now() < wall_deadline) {
    QueryRequest q;
    q.kind = QueryKind::Tasks;
    if (auto r = client.query(q, 2s))
      for (const auto& t : r->tasks)
        if (t.id == reply->task_id && isTerminal(t.status)) done = t;
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_TRUE(done) << "robot:\n" << robot.output() << "\nserver:\n" << server.output();
  EXPECT_EQ(done->status, TaskStatus::Completed) << robot.output();
  EXPECT_GT(base.commandsSeen(), 0);
  EXPECT_LT((base.pose().position() - goal.position()).norm(), 0.2) << robot.output();
  EXPECT_TRUE(robot.running());
  EXPECT_TRUE(server.running());
  if (std::getenv("COBOT_TEST_VERBOSE")) std::cout << robot.output() << server.output();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cobot
