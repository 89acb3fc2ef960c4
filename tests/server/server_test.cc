// cobot-server as a real process, driven by real cobotctl processes (and, where a fixed request
// id is needed, a FleetClient) over DDS on this test's private domain (COBOT_DOMAIN): bookings
// of every task type, infeasible and invalid input, duplicate requests, cancel by the owner and
// refused cancels, no server, restart after kill -9, and cancel notices over SMTP (a real
// aiosmtpd) and into the spool folder; accounts: sign-in with the token file (0600) and
// sign-out, wrong passwords refused, throttled and audited, user administration and the audit
// for administrators only, and a robot's dialog cancel under the PIN policy. Every cobotctl run
// signs in as the test administrator unless it says otherwise. Every wait is on a condition and
// bounded.
#include "common/dds/convert.h"
#include "common/dds/fleet_client.h"
#include "common/dds/limits.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "tests/testing/accounts.h"
#include "tests/testing/ports.h"
#include "tests/testing/scoped_env.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

namespace cobot {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;
using Steady = std::chrono::steady_clock;

fs::path binDir() {
  if (const char* dir = std::getenv("COBOT_BIN_DIR"); dir && *dir) return dir;
  return fs::path(COBOT_BINARY_DIR) / "bin";
}

std::string readFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Polls `condition` every 20 ms until it holds or `limit` passed.
bool waitFor(const std::function<bool()>& condition, std::chrono::milliseconds limit) {
  const auto give_up = Steady::now() + limit;
  while (!condition()) {
    if (Steady::now() > give_up) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

// A child process with its output in files.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const fs::path& out, const fs::path& err) {
    pid_ = ::fork();
    if (pid_ == 0) {
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(o, 1);
      ::dup2(e, 2);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  Child(const Child&) = delete;
  ~Child() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  bool running() const { return pid_ > 0 && !status_; }
  // The exit code (128 + signal when killed), or nullopt if it still runs after `limit`.
  std::optional<int> wait(std::chrono::milliseconds limit) {
    waitFor([&] { return poll(); }, limit);
    return status_;
  }
  void signal(int sig) {
    if (running()) ::kill(pid_, sig);
  }

 private:
  bool poll() {
    if (status_) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) != pid_) return false;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return true;
  }
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// Pings until the server answers: the first requests of a new participant can be lost while the
// server's readers have not yet matched its writers (waitForServer() sees only the client's side).
std::optional<QueryReply> connect(dds::FleetClient& client) {
  std::optional<QueryReply> pong;
  waitFor([&] { return client.waitForServer(1s) && (pong = client.query({.kind = QueryKind::Ping}, 1s)); }, 30s);
  return pong;
}

struct CtlRun {
  int rc = -1;
  std::string out, err;
  json parsed() const {
    auto j = json::parse(out, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << "not JSON: " << out << err;
    return j;
  }
};

// The latest schedule of every robot of the test's server, as the robots (or cobotctl
// schedule) receive them, each on its robot's topic.
class ScheduleWatch {
 public:
  explicit ScheduleWatch(dds::Node& node) {
    for (const char* robot : {"cobot1", "cobot2"}) {
      readers_.push_back(node.reader<msg::RobotSchedule>(dds::topics::robot(robot, dds::topics::kSchedule),
                                                         dds::qos::kSchedule, [this](const msg::RobotSchedule& w) {
                                                           auto s = dds::fromWire<RobotSchedule>(w);
                                                           std::lock_guard lock(mutex_);
                                                           latest_[s.robot] = s;
                                                         }));
    }
  }
  std::map<std::string, RobotSchedule> latest() const {
    std::lock_guard lock(mutex_);
    return latest_;
  }
  // The tasks on all robots' schedules, once `robots` schedules arrived.
  std::set<TaskId> planned(std::size_t robots) const {
    std::set<TaskId> ids;
    const auto all = latest();
    if (all.size() != robots) return ids;
    for (const auto& [robot, s] : all)
      for (const auto& t : s.tasks) ids.insert(t.id);
    return ids;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, RobotSchedule> latest_;
  std::vector<std::unique_ptr<dds::Reader<msg::RobotSchedule>>> readers_;
};

class ServerTest : public ::testing::Test {
 protected:
  ServerTest()
      : dir_(fs::temp_directory_path() / ("cobot_server_test_" + std::to_string(::getpid()) + "_" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    accounts_.emplace(
        dir_ / "accounts",
        std::vector<testing::TestUser>{{"Manuela Veloso", "manuela@example.org", true, "manuela-password"},
                                       {"Joydeep Biswas", "joydeep@example.org", false, "joydeep-password"},
                                       {"Brian Coltin", "brian@example.org", false, "brian-password"},
                                       {"Stephanie Rosenthal", "stephanie@example.org", false, "stephanie-password"}});
    accounts_->signInChildrenAs();
    ::setenv("XDG_CONFIG_HOME", (dir_ / "config").c_str(), 1);
  }
  ~ServerTest() override {
    stopServer();
    if (!HasFailure()) fs::remove_all(dir_);
  }

  fs::path dataDir() const { return dir_ / "data"; }

  // Starts cobot-server on the test's domain and waits until it answers a ping.
  void startServer(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {(binDir() / "cobot-server").string(), "--data-dir", dataDir().string(),
                                     "--log-level", "debug"};
    if (std::find(extra.begin(), extra.end(), "--config") == extra.end())
      argv.insert(argv.end(), {"--robot", "cobot1@elevator", "--robot", "cobot2@lobby", "--users",
                               accounts_->usersFile().string()});
    argv.insert(argv.end(), extra.begin(), extra.end());
    ++starts_;
    server_ = std::make_unique<Child>(argv, dir_ / ("server" + std::to_string(starts_) + ".out"),
                                      dir_ / ("server" + std::to_string(starts_) + ".err"));
    dds::Node node(dds::defaultDdsOptions(), "server-test-ready");
    dds::FleetClient client(node, "ready");
    ASSERT_TRUE(connect(client)) << "cobot-server did not answer: " << serverLog();
  }
  // The example configuration (robots, users, notify settings) with the data folder moved here;
  // its users are deploy/users.yaml's: cobotctl signs in as the demo administrator.
  void startWithTheExampleConfig() {
    startServer({"--config", (fs::path(COBOT_SOURCE_DIR) / "deploy/server.yaml").string()});
    ::setenv("COBOT_USER", "Demo Operator", 1);
    ::setenv("COBOT_PASSWORD_FILE", (fs::path(COBOT_SOURCE_DIR) / "deploy/demo.password").c_str(), 1);
    signedInAsOwner_ = false;
  }
  void stopServer() {
    if (!server_) return;
    server_->signal(SIGTERM);
    EXPECT_EQ(server_->wait(20s), 0) << "cobot-server did not stop cleanly on SIGTERM: " << serverLog();
    server_.reset();
  }
  std::string serverLog() const {
    return readFile(dir_ / ("server" + std::to_string(starts_) + ".err")) +
           readFile(dataDir() / "logs" / "cobot-server.log");
  }

  CtlRun cobotctl(std::vector<std::string> args) {
    args.insert(args.begin(), (binDir() / "cobotctl").string());
    const fs::path out = dir_ / "ctl.out", err = dir_ / "ctl.err";
    Child child(args, out, err);
    CtlRun run;
    const auto rc = child.wait(60s);
    EXPECT_TRUE(rc) << "cobotctl did not finish";
    run.rc = rc.value_or(-1);
    run.out = readFile(out);
    run.err = readFile(err);
    return run;
  }

  // `cobotctl ARGS` signed in as `user`.
  CtlRun as(const std::string& user, std::vector<std::string> args) {
    const auto flags = accounts_->signInArgs(user);
    args.insert(args.begin(), flags.begin(), flags.end());
    return cobotctl(args);
  }

  // `cobotctl --json book ...`: the reply's JSON.
  json book(std::vector<std::string> args, int expected_rc = 0) {
    args.insert(args.begin(), {"--json", "book"});
    const CtlRun run = cobotctl(args);
    EXPECT_EQ(run.rc, expected_rc) << run.out << run.err;
    return run.parsed();
  }

  json tasks(std::vector<std::string> filter = {}) {
    filter.insert(filter.begin(), {"--json", "tasks"});
    const CtlRun run = cobotctl(filter);
    EXPECT_EQ(run.rc, 0) << run.err;
    return run.parsed();
  }

  // Books a task for Joydeep and has him cancel it; returns the task id.
  std::string bookAndCancel() {
    const json reply =
        book({"GoToLocation", "--to", "7405", "--owner", "Joydeep Biswas", "--email", "joydeep@example.org"});
    const std::string id = std::to_string(reply.value("task_id", 0));
    const CtlRun cancelled = signedInAsOwner_ ? as("Joydeep Biswas", {"cancel", id}) : cobotctl({"cancel", id});
    EXPECT_EQ(cancelled.rc, 0) << cancelled.out << cancelled.err;
    return id;
  }

  fs::path dir_;
  std::optional<testing::TestAccounts> accounts_;
  bool signedInAsOwner_ = true;  // bookAndCancel: the owner cancels (else whoever the environment says)
  std::unique_ptr<Child> server_;
  int starts_ = 0;
};

TEST_F(ServerTest, BooksEveryTaskTypeWithCobotctl) {
  startServer();
  const std::vector<std::vector<std::string>> bookings = {
      {"GoToLocation", "--to", "7405", "--owner", "Joydeep Biswas"},
      {"DeliverObject", "--from", "7401", "--to", "Manuela's office", "--object", "coffee", "--owner", "Brian Coltin"},
      {"DeliverMessage", "--to", "7410", "--message", "the seminar moved to 4pm", "--owner", "Brian Coltin"},
      {"Telepresence", "--to", "the meeting room", "--start", "+10m", "--end", "+40m", "--owner",
       "Stephanie Rosenthal"},
      {"MultiObjectDeliver", "--stop", "pickup:7401:mug", "--stop", "dropoff:7430:mug", "--stop", "pickup:7402:book",
       "--stop", "dropoff:7404:book", "--start", "now", "--end", "+2h", "--owner", "Joydeep Biswas", "--email",
       "joydeep@example.org"},
  };
  std::map<TaskId, std::string> booked;
  for (const auto& args : bookings) {
    const json reply = book(args);
    ASSERT_EQ(reply.value("status", ""), "success") << args[0] << ": " << reply.dump();
    EXPECT_TRUE(reply["robot"] == "cobot1" || reply["robot"] == "cobot2") << reply.dump();
    EXPECT_LT(reply["planned_start"].get<std::string>(), reply["planned_end"].get<std::string>());
    booked[reply["task_id"].get<TaskId>()] = args[0];
  }
  ASSERT_EQ(booked.size(), 5u);

  const json list = tasks();
  ASSERT_EQ(list.size(), 5u) << list.dump();
  for (const auto& t : list) {
    EXPECT_EQ(t["type"], booked[t["id"].get<TaskId>()]);
    EXPECT_EQ(t["status"], "scheduled");
    EXPECT_TRUE(t["robot"] == "cobot1" || t["robot"] == "cobot2") << t.dump();
  }
  // The robot filter lists that robot's tasks only. (Not a count against the list above: the
  // server's re-solve after the bookings may move a task from one robot to the other meanwhile.)
  std::size_t filtered = 0;
  for (const std::string robot : {"cobot1", "cobot2"}) {
    const json of_robot = tasks({"--robot", robot});
    filtered += of_robot.size();
    for (const auto& t : of_robot) EXPECT_EQ(t["robot"], robot) << t.dump();
  }
  EXPECT_GT(filtered, 0u);
  EXPECT_EQ(list[1]["to"], "7402");  // "Manuela's office", canonical

  // The users file was read.
  const CtlRun users = cobotctl({"--json", "users"});
  ASSERT_EQ(users.rc, 0) << users.err;
  bool admin = false;
  for (const auto& u : users.parsed())
    if (u["name"] == "Manuela Veloso") admin = u["administrator"].get<bool>();
  EXPECT_TRUE(admin) << users.out;
}

TEST_F(ServerTest, InfeasibleAndInvalidBookingsSayWhy) {
  startServer();
  const json infeasible =
      book({"GoToLocation", "--to", "7430", "--start", "now", "--end", "+30s", "--owner", "Brian Coltin"}, 3);
  EXPECT_EQ(infeasible.value("status", ""), "infeasible");
  EXPECT_FALSE(infeasible.value("reason", "").empty());
  EXPECT_TRUE(infeasible.contains("earliest_fit")) << infeasible.dump();

  const json unknown = book({"GoToLocation", "--to", "Room 9999", "--owner", "Brian Coltin"}, 2);
  EXPECT_EQ(unknown.value("status", ""), "invalid");
  EXPECT_EQ(unknown.value("field", ""), "destination");
  EXPECT_NE(unknown.value("reason", "").find("Room 9999"), std::string::npos);

  const json no_object = book({"DeliverObject", "--from", "7401", "--to", "7405", "--owner", "Brian Coltin"}, 2);
  EXPECT_EQ(no_object.value("field", ""), "object_name") << no_object.dump();

  const CtlRun local = cobotctl({"book", "GoToLocation", "--to", "7405", "--now", "--owner", "Brian Coltin"});
  EXPECT_EQ(local.rc, 2);
  EXPECT_NE(local.err.find("--robot"), std::string::npos) << local.err;

  EXPECT_TRUE(tasks().empty());
}

// Both robots hold 7405 for [T, T+20 s] (windows of 30 s) and exactly [T+30 s, T+50 s], ten
// minutes ahead (so every time here is set by the bookings, not by the clock): a 20 s booking
// there in [T, T+30 s] fits neither before nor right after the first task (it would run into the
// second). The server offers T+50 s, the earliest of its candidates, and booked then, it is.
TEST_F(ServerTest, ARefusedBookingsOfferIsBookedWhenTaken) {
  startServer();
  TimeMs t = 0;
  {
    dds::Node node(dds::defaultDdsOptions(), "server-test");
    dds::FleetClient client(node, "offer");
    const auto pong = connect(client);
    ASSERT_TRUE(pong);
    t = (pong->server_time / kSecondMs + 600) * kSecondMs;
  }
  const TimeMs length = 30 * kSecondMs;
  const auto go = [](TimeMs from, TimeMs to, std::vector<std::string> more = {}) {
    std::vector<std::string> args = {
        "GoToLocation",    "--to",    "7405",        "--start", formatIso8601(from), "--end",
        formatIso8601(to), "--owner", "Brian Coltin"};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  for (const std::string robot : {"cobot1", "cobot2"}) {
    for (const TimeMs from : {t, t + 30 * kSecondMs}) {
      const json held =
          book(go(from, from + (from == t ? length : 20 * kSecondMs), {"--after-current", "--robot", robot}));
      ASSERT_EQ(held.value("status", ""), "success") << held.dump();
      ASSERT_EQ(held.value("planned_start", ""), formatIso8601(from)) << held.dump();
    }
  }
  const std::string offer = formatIso8601(t + 50 * kSecondMs);

  // Any robot: refused with the offer, in text and JSON.
  std::vector<std::string> text = go(t, t + length);
  text.insert(text.begin(), "book");
  const CtlRun refused_text = cobotctl(text);
  EXPECT_EQ(refused_text.rc, 3) << refused_text.out << refused_text.err;
  EXPECT_NE(refused_text.out.find("earliest time it would fit: " + offer +
                                  " (same window length; no earlier candidate start fits)"),
            std::string::npos)
      << refused_text.out;
  const json refused = book(go(t, t + length), 3);
  EXPECT_EQ(refused.value("earliest_fit", ""), offer) << refused.dump();
  EXPECT_EQ(refused.value("earliest_fit_proven", false), true) << refused.dump();
  const json taken = book(go(t + 50 * kSecondMs, t + 50 * kSecondMs + length));
  EXPECT_EQ(taken.value("status", ""), "success") << taken.dump();
  EXPECT_EQ(taken.value("planned_start", ""), offer) << taken.dump();

  // After cobot1's current task: refused with an offer on cobot1, which books on cobot1.
  const json on_robot = book(go(t, t + length, {"--after-current", "--robot", "cobot1"}), 3);
  ASSERT_EQ(on_robot.value("status", ""), "infeasible") << on_robot.dump();
  const auto start = parseTime(on_robot.value("earliest_fit", ""), 0);
  ASSERT_TRUE(start) << on_robot.dump();
  EXPECT_GE(*start, t + 50 * kSecondMs) << on_robot.dump();
  const json taken_on_robot = book(go(*start, *start + length, {"--after-current", "--robot", "cobot1"}));
  EXPECT_EQ(taken_on_robot.value("status", ""), "success") << taken_on_robot.dump();
  EXPECT_EQ(taken_on_robot.value("robot", ""), "cobot1") << taken_on_robot.dump();
  EXPECT_EQ(tasks().size(), 6u);
}

// `cobotctl solve` (no server): an infeasible problem file's offer, in text and JSON.
TEST_F(ServerTest, CobotctlSolveShowsTheOffer) {
  const fs::path file = dir_ / "offer.json";
  std::ofstream(file) << R"({"travel": [[0, 60000], [60000, 0]], "robots": [{"id": "r1", "location": 0}],
    "tasks": [{"id": 1, "entry": 1, "exit": 1, "duration": 20000, "window": [600000, 630000]},
              {"id": 2, "entry": 1, "exit": 1, "duration": 20000, "window": [630000, 650000]},
              {"id": 3, "entry": 1, "exit": 1, "duration": 20000, "window": [600000, 630000]}],
    "new_task": 3})";
  const CtlRun text = cobotctl({"solve", file.string()});
  EXPECT_EQ(text.rc, 3) << text.out << text.err;
  EXPECT_NE(text.out.find("infeasible (proven): "), std::string::npos) << text.out;
  EXPECT_NE(
      text.out.find(
          "earliest time it would fit: 1970-01-01T00:10:50Z (same window length; no earlier candidate start fits)"),
      std::string::npos)
      << text.out;
  const CtlRun as_json = cobotctl({"--json", "solve", file.string()});
  EXPECT_EQ(as_json.rc, 3) << as_json.err;
  const json result = as_json.parsed();
  EXPECT_EQ(result.value("earliest_start", 0), 650000) << result.dump();
  EXPECT_EQ(result.value("earliest_proven", false), true) << result.dump();
  EXPECT_TRUE(result["no_offer"].is_null()) << result.dump();
}

TEST_F(ServerTest, ADuplicateRequestGetsTheSameReplyAndOneTask) {
  startServer();
  dds::Node node(dds::defaultDdsOptions(), "server-test");
  dds::FleetClient client(node, "dup");
  BookingRequest request;
  request.request_id = "duplicate-1";
  request.task.type = TaskType::GoToLocation;
  request.task.destination = "7405";
  request.task.owner_name = "Brian Coltin";
  const auto now = connect(client);
  ASSERT_TRUE(now && accounts_->signIn(client));
  request.task.window_start = now->server_time;
  request.task.window_end = now->server_time + kHourMs;

  const auto first = client.book(request, 10s);
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, ReplyStatus::Success) << first->reason;
  const auto second = client.book(request, 10s);
  ASSERT_TRUE(second);
  EXPECT_EQ(*second, *first);
  const auto listed = client.query({.kind = QueryKind::Tasks}, 10s);
  ASSERT_TRUE(listed);
  ASSERT_EQ(listed->tasks.size(), 1u);
  EXPECT_EQ(listed->tasks[0].id, first->task_id);
}

TEST_F(ServerTest, OnlyTheOwnerCancelsAndARefusalLeavesTheServerServing) {
  startServer();
  const json reply = book({"GoToLocation", "--to", "7405", "--owner", "Joydeep Biswas"});
  const std::string id = std::to_string(reply.value("task_id", 0));

  const CtlRun typed = cobotctl({"cancel", id, "--as", "Joydeep Biswas"});
  EXPECT_EQ(typed.rc, 2) << typed.err;  // a typed name decides nothing
  EXPECT_NE(typed.err.find("signed in"), std::string::npos) << typed.err;
  const CtlRun refused = as("Stephanie Rosenthal", {"--json", "cancel", id});
  EXPECT_EQ(refused.rc, 5) << refused.out << refused.err;
  EXPECT_EQ(refused.parsed().value("status", ""), "unauthorized");
  EXPECT_EQ(tasks()[0]["status"], "scheduled");

  // Still serving: it answers, books and cancels.
  EXPECT_EQ(cobotctl({"ping"}).rc, 0);
  const CtlRun other = as("Stephanie Rosenthal", {"--json", "book", "GoToLocation", "--to", "7430"});
  EXPECT_EQ(other.parsed().value("status", ""), "success") << other.out << other.err;

  const CtlRun cancelled = as("Joydeep Biswas", {"--json", "cancel", id});
  EXPECT_EQ(cancelled.rc, 0) << cancelled.out << cancelled.err;
  EXPECT_EQ(cancelled.parsed().value("owner", ""), "Joydeep Biswas");
  const json gone = tasks({"--status", "cancelled"});
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(std::to_string(gone[0]["id"].get<TaskId>()), id);
  EXPECT_EQ(tasks({"--status", "scheduled"}).size(), 1u);
}

TEST_F(ServerTest, PingWithoutAServerExitsWithFourWithinItsTimeout) {
  const int nobody = (dds::defaultDdsOptions().domain + 100) % 200 + 1;
  const auto start = Steady::now();
  const CtlRun run = cobotctl({"--domain", std::to_string(nobody), "--timeout", "1", "ping"});
  EXPECT_EQ(run.rc, 4) << run.out << run.err;
  EXPECT_NE(run.err.find("no cobot-server answered"), std::string::npos) << run.err;
  // A hang check, not a timing measurement: 1 s timeout plus process start-up and tear-down.
  EXPECT_LT(Steady::now() - start, 15s);
}

TEST_F(ServerTest, NoAcceptedBookingIsLostToKillNine) {
  constexpr int kBookings = 15;
  // No shared memory between the server that is killed and this process (deploy/dds/profiles.xml,
  // loopback_udp: a killed Fast DDS 2.9 process can leave a shared memory port locked, and this
  // process crashed deleting its participant afterwards, about one run in ten under load).
  const testing::ScopedEnv no_shared_memory("COBOT_DDS_PROFILE", "loopback_udp");
  startServer();
  std::set<TaskId> accepted;
  std::int64_t revision_before = 0;
  {
    dds::Node node(dds::defaultDdsOptions(), "server-test");
    ScheduleWatch watch(node);
    dds::FleetClient client(node, "kill9");
    const auto now = connect(client);
    ASSERT_TRUE(now && accounts_->signIn(client));
    const char* places[] = {"7401", "7402", "7403", "7404", "7405", "7406", "7407", "7408"};
    for (int i = 0; i < kBookings; ++i) {
      BookingRequest request;
      request.task.type = TaskType::GoToLocation;
      request.task.destination = places[i % 8];
      request.task.owner_name = "Brian Coltin";
      request.task.window_start = now->server_time;
      request.task.window_end = now->server_time + 3 * kHourMs;
      const auto reply = client.book(request, 10s);
      ASSERT_TRUE(reply) << "no reply to booking " << i;
      ASSERT_EQ(reply->status, ReplyStatus::Success) << reply->reason;
      accepted.insert(reply->task_id);
      if (i + 1 == kBookings) server_->signal(SIGKILL);  // right after the last SUCCESS
    }
    for (const auto& [robot, s] : watch.latest()) revision_before = std::max(revision_before, s.revision);
  }
  ASSERT_EQ(server_->wait(10s), 128 + SIGKILL);
  server_.reset();
  ASSERT_EQ(accepted.size(), static_cast<std::size_t>(kBookings));
  ASSERT_GT(revision_before, 0) << "no schedule was published before the kill";

  startServer();
  dds::Node node(dds::defaultDdsOptions(), "server-test-after");
  ScheduleWatch watch(node);
  dds::FleetClient client(node, "kill9-after");
  ASSERT_TRUE(connect(client) && accounts_->signIn(client));
  const auto listed = client.query({.kind = QueryKind::Tasks}, 10s);
  ASSERT_TRUE(listed);
  std::set<TaskId> found;
  for (const auto& t : listed->tasks) found.insert(t.id);
  EXPECT_EQ(found, accepted);

  // The restarted server re-publishes every robot's schedule, with all the tasks, at higher revisions.
  EXPECT_TRUE(waitFor([&] { return watch.planned(2) == accepted; }, 20s))
      << "tasks on the schedules seen: " << watch.planned(2).size();
  for (const auto& [robot, s] : watch.latest()) EXPECT_GT(s.revision, revision_before) << robot;
}

std::vector<fs::path> filesIn(const fs::path& folder, const std::string& extension = {}) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec))
    if (entry.is_regular_file() && (extension.empty() || entry.path().extension() == extension))
      files.push_back(entry.path());
  return files;
}

// --- accounts --------------------------------------------------------------------------------

mode_t modeOf(const fs::path& path) {
  struct stat st {};
  ::stat(path.c_str(), &st);
  return st.st_mode & 0777;
}

TEST_F(ServerTest, LoginKeepsATokenFileOnly0600AndLogoutRevokesTheToken) {
  startServer();
  ::unsetenv("COBOT_USER");  // these runs use the token file
  ::unsetenv("COBOT_PASSWORD_FILE");
  EXPECT_EQ(cobotctl({"tasks"}).rc, 5);  // not signed in
  const CtlRun login =
      cobotctl({"login", "joydeep biswas", "--password-file", accounts_->passwordFile("Joydeep Biswas").string()});
  ASSERT_EQ(login.rc, 0) << login.out << login.err;
  EXPECT_NE(login.out.find("signed in as Joydeep Biswas"), std::string::npos) << login.out;
  const fs::path file = dir_ / "config" / "cobot" / ("token-domain-" + std::to_string(dds::defaultDdsOptions().domain));
  ASSERT_TRUE(fs::exists(file)) << login.out;
  EXPECT_EQ(modeOf(file), 0600u);
  EXPECT_EQ(modeOf(file.parent_path()), 0700u);
  const std::string token = json::parse(readFile(file)).value("token", "");
  EXPECT_EQ(readFile(file).find("joydeep-password"), std::string::npos);

  const json booked = book({"GoToLocation", "--to", "7405"});  // owner: the signed-in user
  EXPECT_EQ(booked.value("status", ""), "success") << booked.dump();
  EXPECT_EQ(tasks()[0]["owner"], "Joydeep Biswas");
  const CtlRun for_other = cobotctl({"book", "GoToLocation", "--to", "7405", "--owner", "Brian Coltin"});
  EXPECT_EQ(for_other.rc, 5) << for_other.out << for_other.err;

  const CtlRun logout = cobotctl({"logout"});
  EXPECT_EQ(logout.rc, 0) << logout.out << logout.err;
  EXPECT_FALSE(fs::exists(file));
  // The old token is revoked at the server, not just forgotten here.
  dds::Node node(dds::defaultDdsOptions(), "server-test");
  dds::FleetClient client(node, "revoked");
  ASSERT_TRUE(connect(client));
  client.useToken(token);
  const auto refused = client.query({.kind = QueryKind::Tasks}, 10s);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, ReplyStatus::Unauthorized);
  EXPECT_NE(refused->reason.find("revoked"), std::string::npos) << refused->reason;
}

TEST_F(ServerTest, AWrongPasswordIsRefusedThrottledAndAudited) {
  // An hour of backoff after the third failure: the fourth try is held however slowly it comes.
  std::ofstream(dir_ / "server.yaml") << "server:\n  users: accounts/users.yaml\n"
                                         "  robots: [{id: cobot1, start: elevator}, {id: cobot2, start: lobby}]\n"
                                         "  accounts: {login_backoff_ms: 3600000, login_backoff_max_ms: 3600000}\n";
  startServer({"--config", (dir_ / "server.yaml").string()});
  const fs::path wrong = dir_ / "wrong.password";
  std::ofstream(wrong) << "not-joydeeps-password\n";
  for (int i = 0; i < 3; ++i) {
    const CtlRun run = cobotctl({"--user", "Joydeep Biswas", "--password-file", wrong.string(), "tasks"});
    EXPECT_EQ(run.rc, 5) << run.err;
    EXPECT_NE(run.err.find("wrong user name or password"), std::string::npos) << run.err;
  }
  // The right password now waits.
  const CtlRun held = as("Joydeep Biswas", {"tasks"});
  EXPECT_EQ(held.rc, 5) << held.err;
  EXPECT_NE(held.err.find("try again in"), std::string::npos) << held.err;

  const CtlRun audit = cobotctl({"--json", "audit"});
  ASSERT_EQ(audit.rc, 0) << audit.err;
  int failed = 0;
  for (const auto& e : audit.parsed())
    if (e["kind"] == "login-failed" && e["who"] == "Joydeep Biswas") {
      ++failed;
      EXPECT_NE(e["identity"].get<std::string>().find("cobotctl-"), std::string::npos) << e.dump();
    }
  EXPECT_EQ(failed, 3) << audit.out;
  const CtlRun not_admin = as("Stephanie Rosenthal", {"audit"});
  EXPECT_EQ(not_admin.rc, 5) << not_admin.out << not_admin.err;
}

TEST_F(ServerTest, OnlyAnAdministratorManagesUsers) {
  startServer();
  const fs::path secret = dir_ / "eve.password";
  std::ofstream(secret) << "eve-password-1\n";
  const std::vector<std::string> add = {"users",           "add",           "Eve",          "--email",
                                        "eve@example.org", "--secret-file", secret.string()};
  const CtlRun refused = as("Stephanie Rosenthal", add);
  EXPECT_EQ(refused.rc, 5) << refused.out << refused.err;
  EXPECT_EQ(as("Stephanie Rosenthal", {"users", "role", "Stephanie Rosenthal", "administrator"}).rc, 5);
  const CtlRun added = cobotctl(add);
  ASSERT_EQ(added.rc, 0) << added.out << added.err;
  const CtlRun eve = cobotctl({"--user", "Eve", "--password-file", secret.string(), "--json", "tasks"});
  EXPECT_EQ(eve.rc, 0) << eve.err;
  EXPECT_EQ(cobotctl({"users", "remove", "Eve"}).rc, 0);
  EXPECT_EQ(cobotctl({"--user", "Eve", "--password-file", secret.string(), "tasks"}).rc, 5);
}

// A request through a robot (on the robot's own request topics, which only it may write on a
// secure bus) carries no token: the server's dialog policy decides its cancel. Here "pin".
TEST_F(ServerTest, ARobotsDialogCancelsUnderThePinPolicy) {
  startServer({"--dialog-cancel", "pin"});
  const json booked =
      book({"GoToLocation", "--to", "7430", "--owner", "Joydeep Biswas", "--email", "joydeep@example.org"});
  ASSERT_EQ(booked.value("status", ""), "success") << booked.dump();
  const TaskId id = booked["task_id"].get<TaskId>();
  const std::string robot = booked["robot"];
  // The robot reports the task as its current one.
  dds::Node node(dds::defaultDdsOptions(), "server-test-robot");
  auto status = node.writer<msg::RobotStatus>(dds::topics::robot(robot, dds::topics::kStatus), dds::qos::kStatus);
  RobotStatus s;
  s.robot = robot;
  s.mode = RobotMode::Executing;
  s.current_task = id;
  s.schedule_revision = dds::limits::kMaxRevision;
  dds::FleetClient dialog(node, "cobot-robot-" + robot, robot);
  ASSERT_TRUE(connect(dialog));
  ASSERT_TRUE(waitFor(
      [&] {
        status->write(dds::toWire<msg::RobotStatus>(s));
        return tasks({"--status", "active"}).size() == 1u;
      },
      20s))
      << serverLog();

  const auto cancel = [&](const std::string& pin) {
    const auto reply = dialog.cancel({.robot = robot, .requester = "Joydeep Biswas", .pin = pin}, 10s);
    EXPECT_TRUE(reply);
    return reply.value_or(CancelReply{});
  };
  const CancelReply no_pin_set = cancel("1234");
  EXPECT_EQ(no_pin_set.status, ReplyStatus::Unauthorized);
  EXPECT_NE(no_pin_set.reason.find("no PIN"), std::string::npos) << no_pin_set.reason;
  const fs::path pin = dir_ / "pin";
  std::ofstream(pin) << "2468\n";
  const CtlRun set = as("Joydeep Biswas", {"users", "pin", "--secret-file", pin.string()});
  ASSERT_EQ(set.rc, 0) << set.out << set.err;
  EXPECT_EQ(cancel("").field, "pin");  // the dialog is told to ask for it
  EXPECT_EQ(cancel("1357").status, ReplyStatus::Unauthorized);
  EXPECT_EQ(tasks({"--status", "active"}).size(), 1u);
  const CancelReply done = cancel("2468");
  EXPECT_EQ(done.status, ReplyStatus::Success) << done.reason;
  EXPECT_EQ(tasks({"--status", "cancelled"}).size(), 1u);
  // Such a request may do nothing else.
  const auto listed = dialog.query({.kind = QueryKind::Tasks}, 10s);
  ASSERT_TRUE(listed);
  EXPECT_EQ(listed->status, ReplyStatus::Unauthorized);

  const CtlRun audit = cobotctl({"--json", "audit"});
  ASSERT_EQ(audit.rc, 0) << audit.err;
  int refused = 0, cancelled = 0;
  for (const auto& e : audit.parsed()) {
    if (e["robot"] != robot) continue;
    refused += e["kind"] == "cancel-refused";
    cancelled += e["kind"] == "cancel";
  }
  EXPECT_EQ(refused, 3) << audit.out;
  EXPECT_EQ(cancelled, 1) << audit.out;
  // The owner is mailed.
  EXPECT_TRUE(waitFor([&] { return !filesIn(dataDir() / "notices", ".eml").empty(); }, 20s)) << serverLog();
}

// --- notices --------------------------------------------------------------------------------

TEST_F(ServerTest, ACancelNoticeIsDeliveredOverSmtp) {
  if (std::system("/usr/bin/python3 -c 'import aiosmtpd' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 -m aiosmtpd is not available";
  const int port = testing::freeLoopbackPort();
  const fs::path maildir = dir_ / "maildir";
  Child smtpd({"/usr/bin/python3", "-m", "aiosmtpd", "-n", "-l", "127.0.0.1:" + std::to_string(port), "-c",
               "aiosmtpd.handlers.Mailbox", maildir.string()},
              dir_ / "smtpd.out", dir_ / "smtpd.err");
  ASSERT_TRUE(waitFor([&] { return testing::acceptsConnections(port); }, 20s)) << readFile(dir_ / "smtpd.err");
  startServer({"--smtp", "smtp://127.0.0.1:" + std::to_string(port)});

  const std::string id = bookAndCancel();
  ASSERT_TRUE(waitFor([&] { return !filesIn(maildir / "new").empty(); }, 20s)) << "no mail arrived; server log:\n"
                                                                               << serverLog();
  const auto mails = filesIn(maildir / "new");
  ASSERT_EQ(mails.size(), 1u);
  const std::string mail = readFile(mails[0]);
  EXPECT_NE(mail.find("X-RcptTo: joydeep@example.org"), std::string::npos) << mail;
  EXPECT_NE(mail.find("Subject: CoBot task #" + id + " was cancelled"), std::string::npos) << mail;
  EXPECT_TRUE(filesIn(dataDir() / "notices").empty()) << "with SMTP nothing goes to the spool";
  smtpd.signal(SIGTERM);
  smtpd.wait(10s);
}

TEST_F(ServerTest, WithoutSmtpACancelNoticeIsSpooledWithTheExampleConfig) {
  startWithTheExampleConfig();
  const std::string id = bookAndCancel();
  const fs::path spool = dataDir() / "notices";
  ASSERT_TRUE(waitFor([&] { return !filesIn(spool, ".eml").empty(); }, 20s))
      << "nothing spooled in " << spool << "; server log:\n"
      << serverLog();
  const auto files = filesIn(spool, ".eml");
  ASSERT_EQ(files.size(), 1u);
  const std::string mail = readFile(files[0]);
  EXPECT_NE(mail.find("Subject: CoBot task #" + id + " was cancelled"), std::string::npos) << mail;
  EXPECT_NE(mail.find("joydeep@example.org"), std::string::npos) << mail;
  EXPECT_NE(mail.find("From: CoBot Fleet <cobot@example.org>"), std::string::npos) << mail;
}

// What the boundary refuses is answered, naming the field, and nothing of it is stored: an
// owner name the JSON writer rejects (an overlong '/') once made `cobotctl tasks --json` fail for
// everybody; stops on a GoToLocation were stored unchecked.
TEST_F(ServerTest, ABookingTheBoundaryRefusesIsAnsweredAndStoresNothing) {
  startServer();
  dds::Node node(dds::defaultDdsOptions(), "server-test");
  dds::FleetClient client(node, "boundary");
  const auto now = connect(client);
  ASSERT_TRUE(now);
  BookingRequest request;
  request.task.type = TaskType::GoToLocation;
  request.task.destination = "7405";
  request.task.owner_name = "Brian \xC0\xAF";
  request.task.window_start = now->server_time;
  request.task.window_end = now->server_time + kHourMs;
  auto reply = client.book(request, 10s);
  ASSERT_TRUE(reply) << serverLog();
  EXPECT_EQ(reply->status, ReplyStatus::Invalid);
  EXPECT_EQ(reply->field, "task.owner_name");
  EXPECT_EQ(reply->reason, "task.owner_name: not valid UTF-8 at byte 6 (0xC0)");

  request.task.owner_name = "Brian Coltin";
  request.task.stops.assign(100, TaskStop{"7405", StopAction::Dropoff, std::string(5000, 'x')});
  reply = client.book(request, 10s);
  ASSERT_TRUE(reply) << serverLog();
  EXPECT_EQ(reply->status, ReplyStatus::Invalid);
  EXPECT_EQ(reply->reason, "task.stops: too many: 100, at most 12");

  EXPECT_TRUE(tasks().empty());  // and `cobotctl --json tasks` works
  EXPECT_NE(serverLog().find("refused a sample on " + dds::topics::request(dds::topics::kBooking)), std::string::npos);
}

// A store error in the mailer thread (another program took the outbox away) does not end the
// server: it logs, backs off and delivers once the store works again.
TEST_F(ServerTest, TheServerOutlivesAStoreErrorInItsMailer) {
  startWithTheExampleConfig();
  const auto sql = [&](const std::string& statement) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dataDir() / "tasks.sqlite").c_str(), &db), SQLITE_OK);
    sqlite3_busy_timeout(db, 5000);
    ASSERT_EQ(sqlite3_exec(db, statement.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    sqlite3_close(db);
  };
  sql("ALTER TABLE outbox RENAME TO outbox_away");
  ASSERT_TRUE(waitFor([&] { return serverLog().find("mailer: round failed") != std::string::npos; }, 20s))
      << serverLog();
  EXPECT_TRUE(server_->running()) << serverLog();
  EXPECT_EQ(cobotctl({"ping"}).rc, 0) << serverLog();
  sql("ALTER TABLE outbox_away RENAME TO outbox");
  const std::string id = bookAndCancel();
  const fs::path spool = dataDir() / "notices";
  ASSERT_TRUE(waitFor([&] { return !filesIn(spool, ".eml").empty(); }, 60s)) << "nothing spooled; server log:\n"
                                                                             << serverLog();
  EXPECT_NE(serverLog().find("mailer: working again"), std::string::npos) << serverLog();
}

}  // namespace
}  // namespace cobot
