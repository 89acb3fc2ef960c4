// An end-to-end fleet for tests: cobot-server (task database in a temporary folder) and
// cobot-sim, which spawns one cobot-robot per robot, all real processes on the test's DDS
// domain and on the sim clock (tests/testing/fleet_launch.h); plus the test's own participant
// (tests/testing/fleet_observer.h) that follows the clock, books through FleetClient, keeps the
// robots' statuses, task events and words, the simulator's ground truth and its passers-by, and
// talks to the robots over the dialog topics as a passer-by would. The server knows the test
// accounts (tests/testing/accounts.h): the harness's client, the scenario and cobotctl (once,
// with `cobotctl login`) sign in as the test administrator, who books for any owner.
// Every process is killed when the harness goes away, pass or fail.
#pragma once

#include "server/store/task_store.h"
#include "tests/testing/accounts.h"
#include "tests/testing/fleet_epoch.h"
#include "tests/testing/fleet_launch.h"
#include "tests/testing/fleet_observer.h"
#include "tests/testing/process.h"
#include "tests/testing/shell.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>

namespace cobot::e2e {

using namespace std::chrono_literals;

// `cobotctl ARGS` on the test's domain (COBOT_DOMAIN is in the environment): its exit code and output.
inline testing::CommandResult cobotctl(const std::string& args) {
  return testing::runCommand((testing::binDir() / "cobotctl").string() + " --timeout 20 " + args);
}

// A task of `type` to `destination` for `owner`, its window the first 20 minutes of the run.
inline Task windowTask(TaskType type, std::string destination, std::string owner, std::string email) {
  Task t;
  t.type = type;
  t.destination = std::move(destination);
  t.owner_name = std::move(owner);
  t.owner_email = std::move(email);
  t.window_start = testing::kFleetEpoch;
  t.window_end = testing::kFleetEpoch + 20 * kMinuteMs;
  return t;
}

// What a robot answered to one utterance: the lines of the dialog step that heard it.
struct DialogReply {
  std::vector<std::string> say;
  std::string state;   // the dialog state the robot rests in ("anything_else", "ended", ...)
  bool ended = false;  // the dialog ended: the robot goes back to its schedule
};

struct FleetSetup {
  std::vector<RobotAt> robots;  // id, start place
  double rate = 10.0;
  std::string scenario;  // YAML; empty: no scenario, the simulation runs until the test ends
  // Unanswered asks continue after this much sim time (the robots' default is 20 s).
  double ask_timeout_s = 5.0;
  std::vector<std::string> server_args;  // extra flags for cobot-server
  std::vector<testing::TestUser> users;  // accounts besides the test administrator
  // id -> the start place its robot process is told instead of its true one (a wrong start).
  std::map<std::string, std::string> told_starts;
};

inline std::vector<std::string> robotIds(const FleetSetup& setup) {
  std::vector<std::string> ids;
  for (const auto& [id, place] : setup.robots) ids.push_back(id);
  return ids;
}

class Fleet {
 public:
  explicit Fleet(FleetSetup setup)
      : setup_(std::move(setup)),
        dir_("e2e"),
        accounts_(dir_.path() / "accounts", setup_.users),
        launch_{dds::defaultDdsOptions(), setup_.robots},
        observer_(launch_.dds, "e2e", robotIds(setup_), keepHistories()) {
    const auto bin = testing::binDir();
    std::vector<std::string> server_args = launch_.serverArgs(data());
    std::vector<std::string> sim_args = launch_.simArgs(setup_.rate);
    sim_args.insert(sim_args.end(),
                    {"--spawn-robots", (bin / "cobot-robot").string(), "--picture", picture().string(), "--wait", "60",
                     "--robot-arg=--ask-timeout=" + std::to_string(setup_.ask_timeout_s)});
    for (const auto& [id, place] : setup_.told_starts)
      sim_args.insert(sim_args.end(), {"--tell-start", id + "@" + place});
    server_args.insert(server_args.end(), setup_.server_args.begin(), setup_.server_args.end());
    for (const auto& a : accounts_.serverArgs()) server_args.push_back(a);
    for (const auto& a : accounts_.signInArgs()) sim_args.push_back(a);
    // cobotctl runs use a token file of the test's own (signIn() makes it), as a person who
    // signed in once: a sign-in per run would cost each run a round trip and a password hash.
    ::setenv("XDG_CONFIG_HOME", (dir_.path() / "config").c_str(), 1);
    ::unsetenv("COBOT_USER");
    ::unsetenv("COBOT_PASSWORD_FILE");
    if (!setup_.scenario.empty()) {
      std::ofstream(dir_.path() / "scenario.yaml") << setup_.scenario;
      sim_args.insert(sim_args.end(), {"--scenario", (dir_.path() / "scenario.yaml").string()});
    }
    server_ = std::make_unique<testing::ChildProcess>(bin / "cobot-server", server_args, dir_.path() / "server.log");
    sim_ = std::make_unique<testing::ChildProcess>(bin / "cobot-sim", sim_args, dir_.path() / "sim.log");
  }

  ~Fleet() {
    // Robots die with the simulator (it terminates them; PR_SET_PDEATHSIG if it is killed).
    sim_->signal(SIGTERM);
    sim_->waitExit(10s);
    sim_.reset();
    server_.reset();
  }

  std::filesystem::path data() const { return dir_.path() / "data"; }
  std::filesystem::path picture() const { return dir_.path() / "run.svg"; }
  testing::ChildProcess& sim() { return *sim_; }
  testing::ChildProcess& server() { return *server_; }
  dds::FleetClient& client() { return observer_.client(); }
  const testing::TestAccounts& accounts() const { return accounts_; }
  const SimClock& clock() const { return observer_.clock(); }
  // Scenario time: fleet time since the epoch.
  TimeMs simNow() const { return clock().now() - testing::kFleetEpoch; }

  std::string logs() { return "--- sim:\n" + sim_->output() + "\n--- server:\n" + server_->output(); }

  // Waits until `done` holds or the sim clock passes `sim_deadline` (scenario time); wall
  // time only bounds the wait.
  template <typename F>
  bool until(F done, TimeMs sim_deadline, std::chrono::seconds wall_bound = 120s) {
    const auto wall_deadline = std::chrono::steady_clock::now() + wall_bound;
    while (!done()) {
      if (simNow() > sim_deadline || std::chrono::steady_clock::now() > wall_deadline) return done();
      std::this_thread::sleep_for(10ms);
    }
    return true;
  }

  // The fleet is up: the server answers, every robot reported on a running clock and hears
  // the dialog topic.
  bool ready() {
    if (!client().waitForServer(60s) || !observer_.waitForClock(60s) || !signIn()) return false;
    if (!observer_.dialog().waitForRobots(60s)) return false;
    return until(
        [&] {
          for (const auto& [id, place] : setup_.robots)
            if (!latestStatus(id)) return false;
          return true;
        },
        60'000);
  }

  std::optional<BookingReply> book(Task task, BookingMode mode = BookingMode::Window, std::string robot = {}) {
    signIn();
    BookingRequest request;
    request.mode = mode;
    request.robot = std::move(robot);
    request.task = std::move(task);
    return client().book(request, 20s);
  }

  std::vector<Task> tasks() {
    signIn();
    QueryRequest q;
    q.kind = QueryKind::Tasks;
    const auto reply = client().query(q, 20s);
    return reply ? reply->tasks : std::vector<Task>{};
  }

  // The task as the server has it now (a query over DDS).
  std::optional<Task> task(TaskId id) {
    for (auto& t : tasks())
      if (t.id == id) return t;
    return std::nullopt;
  }
  // Waits (on the sim clock, up to `sim_deadline`) until the task is finished; its last status.
  std::optional<TaskStatus> finished(TaskId id, TimeMs sim_deadline) {
    std::optional<TaskStatus> status;
    until(
        [&] {
          const auto t = task(id);
          if (t) status = t->status;
          return status && isTerminal(*status);
        },
        sim_deadline);
    return status;
  }

  // The event log of a task, read from the server's database.
  std::vector<store::TaskLogEntry> storedEvents(TaskId id) {
    auto store = store::TaskStore::open(data() / "tasks.sqlite");
    return store.events(id);
  }

  std::optional<RobotStatus> latestStatus(const std::string& robot) {
    std::lock_guard lock(mutex_);
    for (auto it = statuses_.rbegin(); it != statuses_.rend(); ++it)
      if (it->robot == robot) return *it;
    return std::nullopt;
  }
  std::vector<RobotStatus> statuses() {
    std::lock_guard lock(mutex_);
    return statuses_;
  }
  std::vector<TaskEvent> events() {
    std::lock_guard lock(mutex_);
    return events_;
  }

  // ---- talking to a robot, as a passer-by ----

  // Presses `robot`'s Speak button; its greeting.
  DialogReply pressSpeak(const std::string& robot) {
    return exchange(robot, [&] { return observer_.dialog().pressSpeak(robot, clock().now()); });
  }
  // Says `text` to `robot` in a dialog and waits, up to `sim_wait` of fleet time, for the
  // robot's whole reply to it (the lines in reply to its number); no answer: an empty reply.
  DialogReply talk(const std::string& robot, const std::string& text, TimeMs sim_wait = 30 * kSecondMs) {
    return exchange(
        robot, [&] { return observer_.dialog().say(robot, text, clock().now()); }, sim_wait);
  }
  // Says `text` to `robot` without waiting for an answer (e.g. "done" to the ask it makes).
  void tell(const std::string& robot, const std::string& text) { observer_.dialog().say(robot, text, clock().now()); }
  // Waits (on the sim clock, up to `sim_deadline`) until `robot` has said a line containing `part`.
  bool hasSaid(const std::string& robot, const std::string& part, TimeMs sim_deadline) {
    return until(
        [&] {
          for (const auto& w : words())
            if (w.robot == robot && w.text.find(part) != std::string::npos) return true;
          return false;
        },
        sim_deadline);
  }
  // Every line the robots said, in the order heard.
  std::vector<dds::RobotWords> words() {
    std::lock_guard lock(mutex_);
    return words_;
  }
  // The cancel and failure notices the server spooled for the owners (.eml files' texts).
  std::vector<std::string> notices() {
    std::vector<std::string> out;
    std::error_code ec;
    for (const auto& f : std::filesystem::directory_iterator(data() / "notices", ec)) {
      if (f.path().extension() != ".eml") continue;
      std::ifstream in(f.path(), std::ios::binary);
      out.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    return out;
  }

  std::optional<sim::PersonState> person(const std::string& id) {
    std::lock_guard lock(mutex_);
    auto it = people_.find(id);
    return it == people_.end() ? std::nullopt : std::optional(it->second);
  }
  // The simulator's latest ground truth of `robot`.
  std::optional<sim::GroundTruth> truth(const std::string& robot) {
    std::lock_guard lock(mutex_);
    for (auto it = truths_.rbegin(); it != truths_.rend(); ++it)
      if (it->robot_id == robot) return *it;
    return std::nullopt;
  }
  // Every robot's ground truth, in the order heard.
  std::vector<sim::GroundTruth> truths() {
    std::lock_guard lock(mutex_);
    return truths_;
  }

 private:
  // The observer's callbacks: each keeps what it is handed, under the harness's mutex.
  testing::FleetObserverCallbacks keepHistories() {
    return {.status = [this](const RobotStatus& s) { keep(statuses_, s); },
            .task_event = [this](const TaskEvent& e) { keep(events_, e); },
            .truth = [this](const sim::GroundTruth& g) { keep(truths_, g); },
            .passerby =
                [this](const sim::PersonState& p) {
                  std::lock_guard lock(mutex_);
                  people_[p.id] = p;
                },
            .words = [this](const dds::RobotWords& w) { keep(words_, w); }};
  }
  template <typename T>
  void keep(std::vector<T>& history, const T& sample) {
    std::lock_guard lock(mutex_);
    history.push_back(sample);
  }

  // The harness's client, and cobotctl (`cobotctl login`), sign in as the test administrator
  // the first time they need to (tests that only run a scenario never call ready()).
  bool signIn() {
    if (!client().token().empty()) return true;
    if (!accounts_.signIn(client())) return false;
    const auto login = cobotctl("login '" + testing::kTestAdmin.name + "' --password-file '" +
                                accounts_.passwordFile().string() + "'");
    if (login.code != 0) ADD_FAILURE() << "cobotctl login: " << login.out;
    return login.code == 0;
  }

  template <typename Send>
  DialogReply exchange(const std::string& robot, Send send, TimeMs sim_wait = 30 * kSecondMs) {
    // The robot's reply to the utterance: its lines in reply to that number, up to the last.
    const std::int64_t utterance = send();
    DialogReply reply;
    if (!utterance) return reply;
    until(
        [&] {
          std::lock_guard lock(mutex_);
          return std::any_of(words_.begin(), words_.end(), [&](const dds::RobotWords& w) {
            return w.robot == robot && w.in_reply_to == utterance && w.reply_complete;
          });
        },
        simNow() + sim_wait);
    std::lock_guard lock(mutex_);
    for (const auto& w : words_) {
      if (w.robot != robot || w.in_reply_to != utterance) continue;
      if (!w.text.empty()) reply.say.push_back(w.text);
      reply.state = w.state;
      reply.ended = reply.ended || w.end_of_dialog;
    }
    return reply;
  }

  FleetSetup setup_;
  testing::TempDir dir_;
  testing::TestAccounts accounts_;
  testing::FleetLaunch launch_;
  std::mutex mutex_;
  std::vector<RobotStatus> statuses_;
  std::vector<TaskEvent> events_;
  std::vector<sim::GroundTruth> truths_;
  std::map<std::string, sim::PersonState> people_;
  std::vector<dds::RobotWords> words_;
  testing::FleetObserver observer_;  // after what its callbacks touch
  std::unique_ptr<testing::ChildProcess> server_;
  std::unique_ptr<testing::ChildProcess> sim_;
};

// The kinds of a task's stored events, in order ("booked", "started", ..., "completed").
inline std::vector<std::string> kinds(const std::vector<store::TaskLogEntry>& log) {
  std::vector<std::string> out;
  for (const auto& e : log) out.push_back(e.kind);
  return out;
}

}  // namespace cobot::e2e
