// A real cobot-server and a real cobot-robot over DDS, with a fake base in this test: it
// publishes the fleet clock (20x real time), integrates the robot's velocity commands into
// odometry and publishes empty laser scans; it can be carried off (a kidnap the wheels do not
// see). A GoToLocation booked with FleetClient must be completed in the server's database,
// with the base at the destination.
#include "common/dds/convert.h"
#include "common/dds/fleet_client.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/request_reply.h"
#include "common/dds/topics.h"
#include "common/map.h"
#include "tests/testing/accounts.h"
#include "tests/testing/fleet_epoch.h"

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
#include <functional>
#include <iostream>
#include <mutex>
#include <thread>

extern char** environ;

namespace cobot {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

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
// carry() puts the base somewhere else and holds it there until release(): odometry only ever
// integrates the commands, so the robot does not know. track() is where it drove since.
class FakeBase {
 public:
  FakeBase(dds::Node& node, std::string robot, Pose2 start) : robot_(std::move(robot)), pose_(start) {
    clock_ = node.writer<msg::SimClock>(dds::topics::kSimClock, dds::qos::kClock);
    odometry_ = node.writer<msg::Odometry>(dds::topics::robot(robot_, dds::topics::kOdometry), dds::qos::kStream);
    scans_ = node.writer<msg::LaserScan>(dds::topics::robot(robot_, dds::topics::kLaserScan), dds::qos::kStream);
    commands_ = node.reader<msg::VelocityCommand>(dds::topics::robot(robot_, dds::topics::kVelocityCommand),
                                                  dds::qos::kStream, [this](const msg::VelocityCommand& c) {
                                                    if (c.robot_id() != robot_) return;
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
  void carry(const Pose2& to) {
    std::lock_guard lock(mutex_);
    pose_ = to;
    held_ = true;
    track_ = {to.position()};
  }
  std::vector<Vec2> track() const {
    std::lock_guard lock(mutex_);
    return track_;
  }
  void release() {
    std::lock_guard lock(mutex_);
    held_ = false;
  }
  // Stops the clock (and so the robot) until resume(): a step of the test happens between two
  // instants of fleet time, however slow the machine.
  void pause() { paused_ = true; }
  void resume() { paused_ = false; }

 private:
  void run() {
    constexpr TimeMs kStep = 50;
    while (!stop_) {
      if (paused_) {
        std::this_thread::sleep_for(2500us);
        continue;
      }
      const TimeMs now = now_ += kStep;
      msg::SimClock c;
      c.sim_time_ms(now);
      c.rate(20.0);
      c.paused(false);
      clock_->write(c);
      Pose2 odom;
      {
        std::lock_guard lock(mutex_);
        const double dt = kStep / 1000.0;
        const Pose2 moved = held_ ? Pose2{} : Pose2{command_.x() * dt, command_.y() * dt, command_.z() * dt};
        pose_ = compose(pose_, moved);
        odom_ = compose(odom_, moved);
        odom = odom_;
        if (moved != Pose2{}) track_.push_back(pose_.position());
      }
      msg::Odometry o;  // in a frame of its own: where the base started is its origin
      o.robot_id() = robot_;
      o.stamp_ms(now);
      dds::convert(odom, o.pose());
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
  Pose2 odom_;  // what the wheels measured since the start
  bool held_ = false;
  std::vector<Vec2> track_;  // positions, every step it moved
  Eigen::Vector3d command_ = Eigen::Vector3d::Zero();
  int commands_seen_ = 0;
  std::atomic<TimeMs> now_{testing::kFleetEpoch};  // where cobot-sim starts the tests' fleets
  std::atomic<bool> stop_{false};
  std::atomic<bool> paused_{false};
  std::unique_ptr<dds::Writer<msg::SimClock>> clock_;
  std::unique_ptr<dds::Writer<msg::Odometry>> odometry_;
  std::unique_ptr<dds::Writer<msg::LaserScan>> scans_;
  std::unique_ptr<dds::Reader<msg::VelocityCommand>> commands_;
  std::thread thread_;
};

// Server, robot and fake base on this test's domain, the robot starting at the elevator.
class RobotOverDds : public ::testing::Test {
 protected:
  RobotOverDds()
      : dir_(fs::temp_directory_path() / ("cobot-robot-dds-" + std::to_string(getpid()))),
        map_(loadDefaultMap()),
        node_(ddsOptions(), "robot-dds-test"),
        base_(node_, "cobot1", map_.findPlace("elevator")->pose) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    accounts_.emplace(dir_ / "accounts",
                      std::vector<testing::TestUser>{{"Manuela Veloso", "mmv@example.org", false, "manuela-password"}});
    const std::string d = std::to_string(domain());
    startServer();
    robot_.emplace(binDir() + "/cobot-robot",
                   std::vector<std::string>{"--id", "cobot1", "--start", "elevator", "--pose-source", "odometry",
                                            "--sim-clock", "--data-dir", (dir_ / "robot").string(), "--domain", d},
                   dir_ / "robot.log");
    client_.emplace(node_, "robot-dds-test");
  }
  ~RobotOverDds() override {
    if (std::getenv("COBOT_TEST_VERBOSE")) std::cout << logs();
    robot_.reset();
    server_.reset();
    fs::remove_all(dir_);
  }

  static Map loadDefaultMap() { return std::get<Map>(loadMap(defaultMapPath())); }
  static dds::DdsOptions ddsOptions() {
    dds::DdsOptions options;
    options.domain = domain();
    return options;
  }
  std::string logs() const {
    std::string out = "robot:\n" + robot_->output();
    for (int i = 1; i <= server_starts_; ++i) {
      std::ifstream in(dir_ / ("server" + std::to_string(i) + ".log"));
      out += "\nserver (start " + std::to_string(i) + "):\n" + std::string(std::istreambuf_iterator<char>(in), {});
    }
    return out;
  }

  std::optional<BookingReply> bookGoTo(const std::string& destination, const std::string& owner) {
    BookingRequest request;
    request.task.type = TaskType::GoToLocation;
    request.task.destination = destination;
    request.task.owner_name = owner;
    request.task.window_start = base_.now();
    request.task.window_end = base_.now() + kHourMs;
    return client_->book(request, 5s);
  }

  // Waits (on sim time, bounded by a wall timeout) until `done` holds.
  bool waitFor(const std::function<bool()>& done, TimeMs sim_limit = 5 * kMinuteMs) {
    const auto wall_deadline = std::chrono::steady_clock::now() + 40s;
    const TimeMs sim_deadline = base_.now() + sim_limit;
    while (base_.now() < sim_deadline && std::chrono::steady_clock::now() < wall_deadline) {
      if (done()) return true;
      std::this_thread::sleep_for(50ms);
    }
    return done();
  }

  std::optional<Task> serverTask(TaskId id) {
    QueryRequest q;
    q.kind = QueryKind::Tasks;
    if (auto r = client_->query(q, 2s))
      for (const auto& t : r->tasks)
        if (t.id == id) return t;
    return std::nullopt;
  }
  bool ended(TaskId id) {
    auto t = serverTask(id);
    return t && isTerminal(t->status);
  }

  fs::path dir_;
  Map map_;
  dds::Node node_;
  FakeBase base_;
  void startServer() {
    std::vector<std::string> args{"--data-dir", (dir_ / "server").string(), "--robot", "cobot1@elevator", "--sim-clock",
                                  "--domain",   std::to_string(domain())};
    for (const auto& a : accounts_->serverArgs()) args.push_back(a);
    server_.emplace(binDir() + "/cobot-server", args, dir_ / ("server" + std::to_string(++server_starts_) + ".log"));
  }

  int server_starts_ = 0;
  std::optional<Process> server_;
  std::optional<Process> robot_;
  std::optional<testing::TestAccounts> accounts_;
  std::optional<dds::FleetClient> client_;
};

TEST_F(RobotOverDds, ABookedGoToLocationIsCarriedOutAndCompletedInTheServer) {
  ASSERT_TRUE(client_->waitForServer(20s) && accounts_->signIn(*client_)) << logs();
  const auto reply = bookGoTo("7415", "Ann");
  ASSERT_TRUE(reply) << logs();
  ASSERT_EQ(reply->status, ReplyStatus::Success) << reply->reason;
  EXPECT_EQ(reply->robot, "cobot1");

  ASSERT_TRUE(waitFor([&] { return ended(reply->task_id); })) << logs();
  EXPECT_EQ(serverTask(reply->task_id)->status, TaskStatus::Completed) << logs();
  EXPECT_GT(base_.commandsSeen(), 0);
  EXPECT_LT((base_.pose().position() - map_.findPlace("7415")->pose.position()).norm(), 0.2) << logs();
  EXPECT_TRUE(robot_->running());
  EXPECT_TRUE(server_->running());
}

// The paper's interruption: "Speak" stops the busy robot, an inquiry is answered, and the
// task's owner cancels it by dialog; the server cancels it and the robot drops it.
TEST_F(RobotOverDds, ThePressedSpeakButtonStopsTheRobotAndItsOwnerCancelsTheTaskByDialog) {
  std::mutex mutex;
  std::vector<std::string> said;
  RobotStatus status;
  auto words = node_.reader<msg::DialogOutput>(dds::topics::robot("cobot1", dds::topics::kDialogOutput),
                                               dds::qos::kStream, [&](const msg::DialogOutput& o) {
                                                 std::lock_guard lock(mutex);
                                                 said.push_back(o.text());
                                               });
  auto statuses = node_.reader<msg::RobotStatus>(dds::topics::robot("cobot1", dds::topics::kStatus), dds::qos::kStatus,
                                                 [&](const msg::RobotStatus& w) {
                                                   std::lock_guard lock(mutex);
                                                   status = dds::fromWire<RobotStatus>(w);
                                                 });
  auto speak =
      node_.writer<msg::DialogInput>(dds::topics::robot("cobot1", dds::topics::kDialogInput), dds::qos::kStream);
  auto current = [&] {
    std::lock_guard lock(mutex);
    return status;
  };
  auto heard = [&](const std::string& phrase) {
    std::lock_guard lock(mutex);
    return std::any_of(said.begin(), said.end(), [&](const auto& s) { return s.find(phrase) != std::string::npos; });
  };
  auto say = [&](const std::string& text, bool button) {
    msg::DialogInput in;
    in.robot_id() = "cobot1";
    in.speaker_id() = "test";
    in.stamp_ms(base_.now());
    in.speak_button(button);
    in.text(text);
    ASSERT_TRUE(speak->write(in));
  };

  ASSERT_TRUE(client_->waitForServer(20s) && accounts_->signIn(*client_)) << logs();
  const auto reply = bookGoTo("7431", "Manuela Veloso");  // 30 m down the corridor
  ASSERT_TRUE(reply && reply->status == ReplyStatus::Success) << logs();
  ASSERT_TRUE(waitFor([&] {
    return current().current_task == reply->task_id && current().mode == RobotMode::Executing;
  })) << logs();
  ASSERT_TRUE(speak->waitForReaders(1, 10s));
  ASSERT_TRUE(
      waitFor([&] { return (base_.pose().position() - map_.findPlace("elevator")->pose.position()).norm() > 1.0; }));

  say("", true);
  ASSERT_TRUE(waitFor([&] { return current().mode == RobotMode::InDialog; })) << logs();
  const TimeMs entered = base_.now();
  ASSERT_TRUE(waitFor([&] { return base_.now() > entered + kSecondMs; }));  // the stop command is through
  const Pose2 stopped = base_.pose();
  const TimeMs since = base_.now();
  ASSERT_TRUE(waitFor([&] { return base_.now() > since + 5 * kSecondMs; }));
  EXPECT_LT((base_.pose().position() - stopped.position()).norm(), 0.1);  // it holds still while in dialog
  EXPECT_EQ(current().current_task, reply->task_id);                      // and keeps its task

  say("where are you going", false);
  ASSERT_TRUE(waitFor([&] { return heard("I am on my way"); })) << logs();
  say("cancel your task", false);
  ASSERT_TRUE(waitFor([&] { return heard("May I have your name?"); })) << logs();
  say("Manuela Veloso", false);
  ASSERT_TRUE(waitFor([&] { return heard("Task has been cancelled."); })) << logs();
  ASSERT_TRUE(waitFor([&] { return ended(reply->task_id); })) << logs();
  EXPECT_EQ(serverTask(reply->task_id)->status, TaskStatus::Cancelled);
  ASSERT_TRUE(waitFor([&] { return current().current_task == 0; })) << logs();

  say("no", false);  // nothing else: the dialog ends and the robot is idle
  ASSERT_TRUE(waitFor([&] { return current().mode == RobotMode::Idle; })) << logs();
}

// NEW_TASK_NOW through the real server: the robot's GoToLocation is preempted, the new task is
// done first, then the interrupted one resumes and completes.
TEST_F(RobotOverDds, ANowBookingPreemptsAGoToWhichResumesAfterAndCompletes) {
  std::mutex mutex;
  std::vector<TaskId> current_tasks;  // the robot's current task, each time it changes
  auto statuses = node_.reader<msg::RobotStatus>(
      dds::topics::robot("cobot1", dds::topics::kStatus), dds::qos::kStatus, [&](const msg::RobotStatus& w) {
        std::lock_guard lock(mutex);
        if (current_tasks.empty() || current_tasks.back() != w.current_task_id())
          current_tasks.push_back(w.current_task_id());
      });
  auto seen = [&] {
    std::lock_guard lock(mutex);
    std::vector<TaskId> nonzero;
    for (TaskId id : current_tasks)
      if (id != 0) nonzero.push_back(id);
    return nonzero;
  };

  ASSERT_TRUE(client_->waitForServer(20s) && accounts_->signIn(*client_)) << logs();
  const auto first = bookGoTo("7431", "Ann");  // 30 m away
  ASSERT_TRUE(first && first->status == ReplyStatus::Success) << logs();
  ASSERT_TRUE(waitFor([&] { return seen() == std::vector<TaskId>{first->task_id}; })) << logs();
  ASSERT_TRUE(
      waitFor([&] { return (base_.pose().position() - map_.findPlace("elevator")->pose.position()).norm() > 1.0; }));

  BookingRequest now;
  now.mode = BookingMode::Now;
  now.robot = "cobot1";
  now.task.type = TaskType::GoToLocation;
  now.task.destination = "lobby";
  now.task.owner_name = "Adam";
  now.task.window_end = base_.now() + kHourMs;
  const auto second = client_->book(now, 5s);
  ASSERT_TRUE(second && second->status == ReplyStatus::Success) << (second ? second->reason : "") << logs();

  ASSERT_TRUE(waitFor([&] { return ended(first->task_id) && ended(second->task_id); }, 10 * kMinuteMs)) << logs();
  EXPECT_EQ(serverTask(second->task_id)->status, TaskStatus::Completed);
  EXPECT_EQ(serverTask(first->task_id)->status, TaskStatus::Completed);
  EXPECT_EQ(seen(), (std::vector<TaskId>{first->task_id, second->task_id, first->task_id})) << logs();
  EXPECT_LT((base_.pose().position() - map_.findPlace("7431")->pose.position()).norm(), 0.2) << logs();
}

// Carried off mid-way into the other corridor (the wheels do not know) and told where it is
// now (what `cobotctl pose` sends): the navigation plans again from there, around the offices
// between the corridors. The old plan's carrot, in the south corridor, is straight through
// them: this fake base has no walls, so only the track tells.
TEST_F(RobotOverDds, ANavigationInProgressReplansFromAPoseAnOperatorSets) {
  ASSERT_TRUE(client_->waitForServer(20s) && accounts_->signIn(*client_)) << logs();
  const Pose2 goal = map_.findPlace("7431")->pose;
  const auto trip = bookGoTo("7431", "Ann");  // 30 m down the south corridor
  ASSERT_TRUE(trip && trip->status == ReplyStatus::Success) << logs();
  ASSERT_TRUE(waitFor([&] {
    return (base_.pose().position() - map_.findPlace("elevator")->pose.position()).norm() > 1.0;
  })) << logs();

  const Pose2 there{52.0, 18.9, 0.0};  // in the north corridor
  base_.carry(there);
  dds::RequestClient<msg::SetPoseRequest, msg::SetPoseReply> operator_(node_, dds::setPoseChannel("cobot1"),
                                                                       dds::makeClientId("robot-dds-test"));
  SetPoseRequest request;
  request.robot = "cobot1";
  request.pose = there;
  const auto answer = operator_.call(dds::toWire<msg::SetPoseRequest>(request), 10s);
  ASSERT_TRUE(answer) << logs();
  const auto reply = dds::fromWire<SetPoseReply>(*answer);
  EXPECT_EQ(reply.status, ReplyStatus::Success) << reply.reason;
  EXPECT_EQ(reply.robot, "cobot1");
  EXPECT_LT((reply.pose.position() - there.position()).norm(), 0.01);
  base_.release();

  ASSERT_TRUE(waitFor([&] { return ended(trip->task_id); })) << logs();
  EXPECT_EQ(serverTask(trip->task_id)->status, TaskStatus::Completed) << logs();
  EXPECT_LT((base_.pose().position() - goal.position()).norm(), 0.2) << logs();
  const auto track = base_.track();
  ASSERT_GT(track.size(), 100u);
  for (std::size_t i = 1; i < track.size(); ++i)
    for (const auto& wall : map_.walls())
      ASSERT_FALSE(segmentsIntersect({track[i - 1], track[i]}, wall))
          << "drove through a wall at (" << track[i].x() << ", " << track[i].y() << ")";

  // A pose off the map is refused with the reason, and the robot stays where it was.
  request.pose = {500.0, 3.0, 0.0};
  const auto refused = operator_.call(dds::toWire<msg::SetPoseRequest>(request), 10s);
  ASSERT_TRUE(refused);
  EXPECT_EQ(dds::fromWire<SetPoseReply>(*refused).status, ReplyStatus::Invalid);
  EXPECT_NE(refused->reason().find("off map"), std::string::npos) << refused->reason();
}

// Task events reach a server that was down when they happened: the robot's event writer keeps
// its recent events (the "events" QoS profile) and the restarted server applies them once. Before,
// a task finished while the server was away stayed active in its database for good.
TEST_F(RobotOverDds, ATaskCompletedWhileTheServerIsDownIsCompletedWhenItIsBack) {
  std::mutex mutex;
  RobotStatus status;
  auto statuses = node_.reader<msg::RobotStatus>(dds::topics::robot("cobot1", dds::topics::kStatus), dds::qos::kStatus,
                                                 [&](const msg::RobotStatus& w) {
                                                   std::lock_guard lock(mutex);
                                                   status = dds::fromWire<RobotStatus>(w);
                                                 });
  auto current = [&] {
    std::lock_guard lock(mutex);
    return status;
  };
  ASSERT_TRUE(client_->waitForServer(20s) && accounts_->signIn(*client_)) << logs();
  const auto trip = bookGoTo("7431", "Ann");
  ASSERT_TRUE(trip && trip->status == ReplyStatus::Success) << logs();
  ASSERT_TRUE(waitFor([&] {
    return current().current_task == trip->task_id && current().mode == RobotMode::Executing;
  })) << logs();

  // The clock stands while the server goes down: the robot is still on its way then.
  base_.pause();
  server_.reset();
  ASSERT_EQ(current().current_task, trip->task_id);
  base_.resume();
  ASSERT_TRUE(waitFor([&] { return current().current_task == 0 && current().mode == RobotMode::Idle; })) << logs();
  EXPECT_LT((base_.pose().position() - map_.findPlace("7431")->pose.position()).norm(), 0.2) << logs();

  startServer();
  ASSERT_TRUE(client_->waitForServer(20s)) << logs();
  ASSERT_TRUE(waitFor([&] { return ended(trip->task_id); }, kMinuteMs)) << logs();
  EXPECT_EQ(serverTask(trip->task_id)->status, TaskStatus::Completed) << logs();
  EXPECT_TRUE(robot_->running());
}

}  // namespace
}  // namespace cobot
