// cobotctl: the command-line client of the fleet. It talks to cobot-server over DDS (login,
// logout, book, cancel, tasks, users, audit, ping), listens to the fleet's topics (schedule,
// status), talks to one robot (say, interrupt, dialog; pose: where it is), and works offline on
// the map (places), on scheduling problem files (solve) and on passwords (hash-password).
// Requests to the server carry the token of `cobotctl login` (credentials.h), or of a sign-in
// for the one command with --user and --password-file.
#include "common/accounts.h"
#include "common/booking.h"
#include "common/dds/convert.h"
#include "common/dds/dialog_link.h"
#include "common/dds/fleet_client.h"
#include "common/dds/options.h"
#include "common/dds/qos.h"
#include "common/dds/request_reply.h"
#include "common/dds/topics.h"
#include "common/map.h"
#include "common/schedule_svg.h"
#include "common/time.h"
#include "server/accounts/secrets.h"
#include "server/cobotctl/credentials.h"
#include "server/cobotctl/output.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <numbers>
#include <set>
#include <sstream>
#include <thread>

namespace {

using namespace std::chrono_literals;
using cobot::ExitCode;
using nlohmann::json;

struct Common {
  cobot::dds::DdsOptions dds;
  double timeout_s = 5.0;
  bool json = false;
  std::string user, password_file;  // sign in for this one command
  std::string map_file = cobot::defaultMapPath().string();
  std::chrono::milliseconds timeout() const { return std::chrono::milliseconds(static_cast<long>(timeout_s * 1000)); }
};

struct BookArgs {
  std::string type, to, from, object, message, start, end, robot, owner, email;
  std::vector<std::string> stops;  // "pickup:PLACE:OBJECT" / "dropoff:PLACE:OBJECT"
  int priority = 1;
  bool now = false, after_current = false;
};

void printOrJson(const Common& c, const json& j, const std::string& text) {
  if (c.json)
    std::cout << j.dump(2) << "\n";
  else
    std::cout << text;
}

int noServer(const Common& c) {
  std::cerr << "cobotctl: no cobot-server answered on DDS domain " << c.dds.domain << " (profile '" << c.dds.profile
            << "') within " << c.timeout_s << " s\n";
  return cobot::kExitNoServer;
}

int invalid(const std::string& what) {
  std::cerr << "cobotctl: " << what << "\n";
  return cobot::kExitInvalid;
}

// Waits until the server answers a ping, within the timeout; the pong carries the fleet's clock
// (the sim clock in simulation), from which relative times such as "+10m" are taken. Pings are
// repeated: waitForServer() sees only our side of the match, and a request written before the
// server's reader matched our writer is lost (volatile reader), which made a first request
// time out now and then with the server running.
std::optional<cobot::QueryReply> connect(cobot::dds::FleetClient& client, const Common& c) {
  const auto deadline = std::chrono::steady_clock::now() + c.timeout();
  const auto left = [&] {
    return std::max(0ms,
                    std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
  };
  if (!client.waitForServer(left())) return std::nullopt;
  do {
    if (auto pong = client.query({.kind = cobot::QueryKind::Ping}, std::min(left(), 500ms))) return pong;
  } while (left() > 0ms);
  return std::nullopt;
}

int unauthorized(const std::string& what) {
  std::cerr << "cobotctl: " << what << "\n";
  return cobot::kExitUnauthorized;
}

// A client that is connected and signed in: with --user (a sign-in for this command, signed out
// again at the end), or with the token `cobotctl login` stored. `failed` holds the exit code
// when either did not work.
class SignedIn {
 public:
  explicit SignedIn(const Common& c) : c_(c), node_(c.dds, "cobotctl"), client_(node_, "cobotctl") {
    pong_ = connect(client_, c);
    if (!pong_) {
      failed = noServer(c);
      return;
    }
    if (c.user.empty()) {
      const auto stored = cobot::cobotctl::loadToken(cobot::cobotctl::tokenFile(c.dds.domain));
      if (!stored) {
        failed = unauthorized("not signed in on DDS domain " + std::to_string(c.dds.domain) +
                              ": run `cobotctl login NAME` (or give --user NAME --password-file FILE)");
        return;
      }
      client_.useToken(stored->token);
      return;
    }
    const std::string password = cobot::cobotctl::readSecret("password for " + c.user, c.password_file);
    const auto reply = client_.login(c.user, password, c.timeout());
    if (!reply) {
      failed = noServer(c);
      return;
    }
    if (reply->status != cobot::ReplyStatus::Success) {
      std::cerr << "cobotctl: sign-in as '" << c.user << "' refused: " << reply->reason << "\n";
      failed = cobot::exitCodeFor(reply->status);
      return;
    }
    signed_in_here_ = true;
  }
  ~SignedIn() {
    if (signed_in_here_) client_.logout(c_.timeout());
  }
  cobot::dds::FleetClient& client() { return client_; }
  cobot::TimeMs now() const { return pong_ ? pong_->server_time : 0; }
  std::optional<int> failed;

 private:
  const Common& c_;
  cobot::dds::Node node_;
  cobot::dds::FleetClient client_;
  std::optional<cobot::QueryReply> pong_;
  bool signed_in_here_ = false;
};

int runLogin(const Common& c, const std::string& name) {
  const std::string user = name.empty() ? c.user : name;
  if (user.empty()) return invalid("login: give the user name (cobotctl login NAME)");
  cobot::dds::Node node(c.dds, "cobotctl");
  cobot::dds::FleetClient client(node, "cobotctl");
  if (!connect(client, c)) return noServer(c);
  const std::string password = cobot::cobotctl::readSecret("password for " + user, c.password_file);
  const auto reply = client.login(user, password, c.timeout());
  if (!reply) return noServer(c);
  if (reply->status != cobot::ReplyStatus::Success) {
    std::cerr << "cobotctl: sign-in as '" << user << "' refused: " << reply->reason << "\n";
    return cobot::exitCodeFor(reply->status);
  }
  const auto file = cobot::cobotctl::tokenFile(c.dds.domain);
  cobot::cobotctl::saveToken(file, {reply->token, reply->user, reply->administrator, reply->expires, c.dds.domain});
  printOrJson(c,
              {{"user", reply->user},
               {"administrator", reply->administrator},
               {"expires", cobot::formatIso8601(reply->expires)},
               {"token_file", file.string()}},
              "signed in as " + reply->user + (reply->administrator ? " (administrator)" : "") + " until " +
                  cobot::formatIso8601(reply->expires) + " (fleet time); token in " + file.string() + "\n");
  return cobot::kExitSuccess;
}

int runLogout(const Common& c) {
  const auto file = cobot::cobotctl::tokenFile(c.dds.domain);
  const auto stored = cobot::cobotctl::loadToken(file);
  if (!stored) return unauthorized("not signed in on DDS domain " + std::to_string(c.dds.domain));
  cobot::dds::Node node(c.dds, "cobotctl");
  cobot::dds::FleetClient client(node, "cobotctl");
  if (!connect(client, c)) return noServer(c);
  const auto reply = client.logout(c.timeout(), stored->token);
  if (!reply) return noServer(c);
  cobot::cobotctl::forgetToken(file);
  if (reply->status != cobot::ReplyStatus::Success) {
    std::cerr << "cobotctl: the server did not revoke the token (" << reply->reason << "); removed it here\n";
    return cobot::exitCodeFor(reply->status);
  }
  std::cout << "signed out " << stored->user << "; the token is revoked\n";
  return cobot::kExitSuccess;
}

struct UserArgs {
  std::string name, email, role, secret_file;
  bool administrator = false, clear = false;
};

int runUserChange(const Common& c, cobot::UserOp op, const UserArgs& a) {
  cobot::UserRequest request{.op = op, .name = a.name, .email = a.email};
  if (op == cobot::UserOp::Add) request.administrator = a.administrator;
  if (op == cobot::UserOp::Role) {
    if (a.role != "user" && a.role != "administrator" && a.role != "admin")
      return invalid("role: 'user' or 'administrator', not '" + a.role + "'");
    request.administrator = a.role != "user";
  }
  const std::string whose = a.name.empty() ? "your" : a.name + "'s";
  if (op == cobot::UserOp::Add || op == cobot::UserOp::Password)
    request.secret = cobot::cobotctl::readSecret("new password for " + (a.name.empty() ? std::string("you") : a.name),
                                                 a.secret_file, true);
  if (op == cobot::UserOp::Pin && !a.clear)
    request.secret = cobot::cobotctl::readSecret(whose + " new PIN", a.secret_file, true);
  SignedIn session(c);
  if (session.failed) return *session.failed;
  const auto reply = session.client().manageUser(request, c.timeout());
  if (!reply) return noServer(c);
  if (reply->status != cobot::ReplyStatus::Success) {
    std::cerr << "cobotctl: " << toString(reply->status) << ": " << reply->reason << "\n";
    return cobot::exitCodeFor(reply->status);
  }
  std::cout << "users " << toString(op) << (a.name.empty() ? "" : " " + a.name) << ": done\n";
  return cobot::kExitSuccess;
}

int runAudit(const Common& c, const std::string& since) {
  SignedIn session(c);
  if (session.failed) return *session.failed;
  const auto from = since.empty() ? std::optional<cobot::TimeMs>(0) : cobot::parseTime(since, session.now());
  if (!from) return invalid("--since: cannot read time '" + since + "' (ISO 8601 like 2026-12-12T14:30)");
  const auto reply = session.client().audit({.since = *from}, c.timeout());
  if (!reply) return noServer(c);
  if (reply->status != cobot::ReplyStatus::Success) {
    std::cerr << "cobotctl: " << reply->reason << "\n";
    return cobot::exitCodeFor(reply->status);
  }
  std::cout << cobot::cobotctl::formatAudit(reply->entries, c.json);
  if (reply->more)
    std::cerr << "cobotctl: more entries than one reply carries: ask again --since the last one's time\n";
  return cobot::kExitSuccess;
}

int runHashPassword(const Common& c) {
  const std::string password = cobot::cobotctl::readSecret("password", c.password_file, c.password_file.empty());
  if (auto e = cobot::checkPassword("password", password)) return invalid(e->message());
  std::cout << cobot::accounts::hashSecret(password) << "\n";
  return cobot::kExitSuccess;
}

int runPing(const Common& c) {
  cobot::dds::Node node(c.dds, "cobotctl");
  cobot::dds::FleetClient client(node, "cobotctl");
  const auto start = std::chrono::steady_clock::now();
  auto reply = connect(client, c);
  if (!reply) return noServer(c);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  printOrJson(c,
              {{"server", reply->server_name},
               {"server_time", cobot::formatIso8601(reply->server_time)},
               {"domain", c.dds.domain},
               {"elapsed_ms", ms}},
              "server '" + reply->server_name + "' answers on domain " + std::to_string(c.dds.domain) +
                  " (fleet time " + cobot::formatIso8601(reply->server_time) + ")\n");
  return cobot::kExitSuccess;
}

int runPlaces(const Common& c) {
  auto loaded = cobot::loadMap(c.map_file);
  if (auto* error = std::get_if<cobot::MapError>(&loaded)) {
    std::cerr << "cobotctl: " << error->message() << "\n";
    return cobot::kExitInvalid;
  }
  const auto& map = std::get<cobot::Map>(loaded);
  std::cout << cobot::cobotctl::formatPlaces(map, c.json);
  return cobot::kExitSuccess;
}

std::optional<cobot::TaskStop> parseStop(const std::string& text) {
  std::stringstream in(text);
  std::string action, place, object;
  if (!std::getline(in, action, ':') || !std::getline(in, place, ':') || !std::getline(in, object)) return std::nullopt;
  auto a = cobot::parseStopAction(action);
  if (!a) return std::nullopt;
  return cobot::TaskStop{place, *a, object};
}

int runBook(const Common& c, const BookArgs& a) {
  auto type = cobot::parseTaskType(a.type);
  if (!type)
    return invalid("unknown task type '" + a.type +
                   "' (GoToLocation, DeliverObject, DeliverMessage, Telepresence, MultiObjectDeliver)");
  if ((a.now || a.after_current) && a.robot.empty()) return invalid("--now and --after-current need --robot");
  if (a.now && a.after_current) return invalid("choose one of --now and --after-current");

  SignedIn session(c);
  if (session.failed) return *session.failed;
  cobot::dds::FleetClient& client = session.client();
  const std::optional<cobot::TimeMs> now = session.now();

  cobot::BookingRequest request;
  request.mode = a.now             ? cobot::BookingMode::Now
                 : a.after_current ? cobot::BookingMode::AfterCurrent
                                   : cobot::BookingMode::Window;
  request.robot = a.robot;
  cobot::Task& t = request.task;
  t.type = *type;
  t.destination = a.to;
  t.start_location = a.from;
  t.object = a.object;
  t.message = a.message;
  t.owner_name = a.owner;
  t.owner_email = a.email;
  t.priority = a.priority;
  for (const auto& s : a.stops) {
    auto stop = parseStop(s);
    if (!stop) return invalid("bad --stop '" + s + "': expected pickup:PLACE:OBJECT or dropoff:PLACE:OBJECT");
    t.stops.push_back(*stop);
  }
  // Window: given, or from now for an hour; `now` and `after-current` bookings get their start
  // from the server (the robot's state), the window end from --end or an hour.
  const auto start = a.start.empty() ? now : cobot::parseTime(a.start, *now);
  if (!start) return invalid("--start: cannot read time '" + a.start + "' (ISO 8601 like 2026-12-12T14:30, or +10m)");
  const auto end =
      a.end.empty() ? std::optional<cobot::TimeMs>(*start + cobot::kHourMs) : cobot::parseTime(a.end, *now);
  if (!end) return invalid("--end: cannot read time '" + a.end + "' (ISO 8601 like 2026-12-12T15:00, or +1h)");
  t.window_start = *start;
  t.window_end = *end;

  auto reply = client.book(request, c.timeout());
  if (!reply) return noServer(c);
  std::cout << cobot::cobotctl::formatBookingReply(*reply, c.json);
  return cobot::exitCodeFor(reply->status);
}

int runCancel(const Common& c, cobot::TaskId id, const std::string& robot, const std::string& as) {
  if (!as.empty())
    return invalid(
        "cancel --as is gone: a cancel is decided on who is signed in, not on a typed name; "
        "sign in as that person (cobotctl login NAME, or --user NAME) and cancel");
  if (id == 0 && robot.empty()) return invalid("give a task id, or --robot R to cancel its current task");
  SignedIn session(c);
  if (session.failed) return *session.failed;
  auto reply = session.client().cancel({.task_id = id, .robot = robot}, c.timeout());
  if (!reply) return noServer(c);
  std::cout << cobot::cobotctl::formatCancelReply(*reply, c.json);
  return cobot::exitCodeFor(reply->status);
}

int runQuery(const Common& c, cobot::QueryKind kind, const std::string& robot, const std::string& status) {
  if (!status.empty() && !cobot::parseTaskStatus(status))
    return invalid("--status: unknown status '" + status +
                   "' (pending, scheduled, active, completed, cancelled, failed)");
  SignedIn session(c);
  if (session.failed) return *session.failed;
  auto reply = session.client().query({.kind = kind, .robot_filter = robot, .status_filter = status}, c.timeout());
  if (!reply) return noServer(c);
  if (reply->status != cobot::ReplyStatus::Success) {
    std::cerr << "cobotctl: " << reply->reason << "\n";
    return cobot::exitCodeFor(reply->status);
  }
  std::cout << (kind == cobot::QueryKind::Users ? cobot::cobotctl::formatUsers(reply->users, c.json)
                                                : cobot::cobotctl::formatTasks(reply->tasks, c.json));
  return cobot::kExitSuccess;
}

// The fleet's robots, as the server names them (each robot's samples are on its own topics).
std::optional<std::vector<std::string>> fleetRobots(cobot::dds::Node& node, const Common& c) {
  cobot::dds::FleetClient client(node, "cobotctl");
  auto pong = connect(client, c);
  if (!pong) return std::nullopt;
  return pong->robots;
}

// Listens on each robot's `leaf` topic for `listen` and keeps the latest sample per robot.
template <typename Wire, typename Core>
std::map<std::string, Core> collect(cobot::dds::Node& node, const Common& c, const std::vector<std::string>& robots,
                                    const char* leaf, const char* qos, std::chrono::milliseconds listen) {
  std::mutex mutex;
  std::map<std::string, Core> latest;
  std::vector<std::unique_ptr<cobot::dds::Reader<Wire>>> readers;
  for (const auto& id : robots) {
    readers.push_back(node.reader<Wire>(cobot::dds::topics::robot(id, leaf), qos, [&, id](const Wire& w) {
      auto core = cobot::dds::fromWire<Core>(w);
      if (core.robot != id) return;  // not what its topic says
      std::lock_guard lock(mutex);
      latest[id] = core;
    }));
  }
  for (const auto& reader : readers) reader->waitForWriters(1, std::min(c.timeout(), 1000ms));
  std::this_thread::sleep_for(listen);
  std::lock_guard lock(mutex);
  return latest;
}

int runSchedule(const Common& c, const std::string& robot, const std::string& svg) {
  cobot::dds::Node node(c.dds, "cobotctl");
  auto robots = fleetRobots(node, c);
  if (!robots) return noServer(c);
  if (!robot.empty() && std::find(robots->begin(), robots->end(), robot) == robots->end()) {
    std::cerr << "cobotctl: the server knows no robot '" << robot << "'\n";
    return cobot::kExitNotFound;
  }
  auto schedules = collect<cobot::msg::RobotSchedule, cobot::RobotSchedule>(
      node, c, robot.empty() ? *robots : std::vector{robot}, cobot::dds::topics::kSchedule, cobot::dds::qos::kSchedule,
      500ms);
  if (schedules.empty()) {
    std::cerr << "cobotctl: no schedule came; on a secure bus only operators may read schedules\n";
    return cobot::kExitNotFound;
  }
  if (!robot.empty()) {
    auto it = schedules.find(robot);
    if (it == schedules.end()) {
      std::cerr << "cobotctl: no schedule published for robot '" << robot << "'\n";
      return cobot::kExitNotFound;
    }
    schedules = {{it->first, it->second}};
  }
  std::vector<cobot::RobotSchedule> list;
  for (auto& [id, s] : schedules) list.push_back(s);
  std::cout << cobot::cobotctl::formatSchedules(list, c.json);
  if (!svg.empty()) {
    // Drawn from the newest revision's planning time: where the fleet stood when it was planned.
    cobot::TimeMs planned_at = 0;
    for (const auto& s : list) planned_at = std::max(planned_at, s.computed_at);
    cobot::writeScheduleSvg(
        svg, list, {.title = "schedules as planned at " + cobot::formatIso8601(planned_at), .now = planned_at});
    std::cerr << "picture: " << svg << "\n";
  }
  return cobot::kExitSuccess;
}

int runStatus(const Common& c) {
  cobot::dds::Node node(c.dds, "cobotctl");
  auto robots = fleetRobots(node, c);
  if (!robots) return noServer(c);
  auto statuses = collect<cobot::msg::RobotStatus, cobot::RobotStatus>(node, c, *robots, cobot::dds::topics::kStatus,
                                                                       cobot::dds::qos::kStatus, 700ms);
  if (statuses.empty()) {
    std::cerr << "cobotctl: no robot publishes status on DDS domain " << c.dds.domain << "\n";
    return cobot::kExitNoServer;
  }
  std::vector<cobot::RobotStatus> list;
  for (auto& [id, s] : statuses) list.push_back(s);
  std::cout << cobot::cobotctl::formatStatuses(list, c.json);
  return cobot::kExitSuccess;
}

// Talking to a robot: DialogInput out (the Speak button, or words), each with its number; the
// robot's reply to it (the DialogOutput lines addressed to this speaker in reply to that number,
// up to the one that closes the reply) printed as it comes. The robot answers on the fleet's
// clock; waits are wall time.
class Conversation {
 public:
  Conversation(const Common& c, std::string robot, std::string speaker)
      : node_(c.dds, "cobotctl"),
        robot_(std::move(robot)),
        speaker_(std::move(speaker)),
        link_(node_, speaker_, {robot_}, [this](const cobot::dds::RobotWords& w) {
          if (w.robot != robot_ || w.to != speaker_ || !w.in_reply_to) return;
          std::lock_guard lock(mutex_);
          auto& reply = replies_[w.in_reply_to];
          if (!w.text.empty()) reply.lines.push_back(w.text);
          reply.complete = reply.complete || w.reply_complete;
          changed_.notify_all();
        }) {}
  bool connect(std::chrono::milliseconds timeout) { return link_.waitForRobots(timeout); }
  // The Speak button or words; the utterance's number (0: not sent).
  std::int64_t send(const std::string& text, bool press_speak) {
    return press_speak ? link_.pressSpeak(robot_) : link_.say(robot_, text);
  }
  // Prints the robot's reply to `utterance` line by line until its last line came (true) or
  // `at_most` passed (false).
  bool printReply(std::int64_t utterance, std::chrono::milliseconds at_most) {
    const auto deadline = std::chrono::steady_clock::now() + at_most;
    std::size_t printed = 0;
    std::unique_lock lock(mutex_);
    const Reply& reply = replies_[utterance];  // std::map: the reference stays valid as others come
    for (;;) {
      for (; printed < reply.lines.size(); ++printed)
        std::cout << robot_ << ": " << reply.lines[printed] << "\n" << std::flush;
      if (reply.complete) break;
      if (!changed_.wait_until(lock, deadline, [&] { return reply.complete || reply.lines.size() > printed; }))
        return false;
    }
    replies_.erase(utterance);
    return true;
  }

 private:
  struct Reply {
    std::vector<std::string> lines;
    bool complete = false;
  };
  cobot::dds::Node node_;
  std::string robot_;
  std::string speaker_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::int64_t, Reply> replies_;
  cobot::dds::DialogLink link_;  // last: its callback uses the members above
};

// One utterance and the robot's whole reply to it; false (after saying so) when it did not come.
bool exchange(Conversation& talk, const Common& c, const std::string& robot, const std::string& text, bool press) {
  const std::int64_t utterance = talk.send(text, press);
  if (!utterance) {
    std::cerr << "cobotctl: could not send to " << robot << "\n";
    return false;
  }
  if (talk.printReply(utterance, c.timeout())) return true;
  std::cerr << "cobotctl: " << robot << " did not answer within " << c.timeout().count() / 1000.0 << " s\n";
  return false;
}

// `say`: words to the robot, which continue the speaker's conversation or start one (`press`:
// the Speak button first, starting over). `interrupt`: the button alone. `dialog`: the button,
// then a line of input at a time, each answered before the next is read.
int runTalk(const Common& c, const std::string& robot, const std::string& speaker, const std::string& text, bool press,
            bool interactive) {
  if (robot.empty()) return invalid("name the robot to talk to");
  Conversation talk(c, robot, speaker);
  if (!talk.connect(c.timeout())) {
    std::cerr << "cobotctl: robot '" << robot << "' does not listen on DDS domain " << c.dds.domain << "\n";
    return cobot::kExitNoServer;
  }
  if (press && !exchange(talk, c, robot, "", true)) return cobot::kExitNoServer;
  if (!interactive) {
    if (!text.empty() && !exchange(talk, c, robot, text, false)) return cobot::kExitNoServer;
    return cobot::kExitSuccess;
  }
  std::string line;
  std::cout << "(talking to " << robot << "; an empty line or end of input stops)\n> " << std::flush;
  while (std::getline(std::cin, line) && !line.empty()) {
    if (!exchange(talk, c, robot, line, false)) return cobot::kExitNoServer;
    std::cout << "> " << std::flush;
  }
  return cobot::kExitSuccess;
}

std::optional<double> parseNumber(const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data() + (text.starts_with('+') ? 1 : 0), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

struct PoseArgs {
  std::string robot;
  std::vector<std::string> where;  // a place, or x y theta_deg
  double sigma_xy = 0.0;           // 0: the robot's default
  double sigma_deg = 0.0;
};

// `cobotctl pose ROBOT (PLACE | X Y THETA_DEG)`: waits until the robot's status is seen (so an
// unknown or absent robot is named as such), then asks the robot to localize again from the
// pose and prints its answer.
int runPose(const Common& c, const PoseArgs& a) {
  cobot::Pose2 told;
  if (a.where.size() == 1) {
    auto loaded = cobot::loadMap(c.map_file);
    if (auto* error = std::get_if<cobot::MapError>(&loaded)) return invalid(error->message());
    const auto& map = std::get<cobot::Map>(loaded);
    const cobot::Place* place = map.findPlace(a.where[0]);
    if (!place)
      return invalid("unknown place '" + a.where[0] + "' on map '" + map.name() + "' (`cobotctl places` lists them; " +
                     "or give x y theta_deg)");
    told = place->pose;
  } else if (a.where.size() == 3) {
    const char* names[] = {"x", "y", "theta_deg"};
    double v[3];
    for (int i = 0; i < 3; ++i) {
      auto n = parseNumber(a.where[i]);
      if (!n) return invalid(std::string(names[i]) + " must be a number, got '" + a.where[i] + "'");
      v[i] = *n;
    }
    told = {v[0], v[1], cobot::normalizeAngle(v[2] * std::numbers::pi / 180.0)};
  } else {
    return invalid("give a place or x y theta_deg after the robot, got " + std::to_string(a.where.size()) + " values");
  }
  if (a.sigma_xy < 0.0 || a.sigma_deg < 0.0) return invalid("--sigma-xy and --sigma-deg must not be negative");

  if (!cobot::dds::topics::validTopicPart(a.robot)) return invalid("'" + a.robot + "' is not a robot id");
  cobot::dds::Node node(c.dds, "cobotctl");
  std::atomic<bool> seen{false};
  auto status = node.reader<cobot::msg::RobotStatus>(
      cobot::dds::topics::robot(a.robot, cobot::dds::topics::kStatus), cobot::dds::qos::kStatus,
      [&](const cobot::msg::RobotStatus& s) { seen = s.robot_id() == a.robot; });
  cobot::dds::RequestClient<cobot::msg::SetPoseRequest, cobot::msg::SetPoseReply> client(
      node, cobot::dds::setPoseChannel(a.robot), cobot::dds::makeClientId("cobotctl"));
  const auto deadline = std::chrono::steady_clock::now() + c.timeout();
  while (!seen && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(20ms);
  if (!seen) {
    // Name the robots there are, as the server knows them.
    const auto robots = fleetRobots(node, c);
    std::string known;
    for (const auto& id : robots.value_or(std::vector<std::string>{})) known += (known.empty() ? "" : ", ") + id;
    std::cerr << "cobotctl: robot '" << a.robot << "' was not seen: no status from it on DDS domain " << c.dds.domain
              << " within " << c.timeout_s << " s ("
              << (robots ? "the fleet's robots: " + (known.empty() ? std::string("none") : known)
                         : std::string("no server answered either"))
              << ")\n";
    return cobot::kExitNotFound;
  }

  cobot::SetPoseRequest request;
  request.robot = a.robot;
  request.pose = told;
  request.sigma_xy = a.sigma_xy;
  request.sigma_theta = a.sigma_deg * std::numbers::pi / 180.0;
  const auto left =
      std::max(0ms, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
  const auto wire = client.call(cobot::dds::toWire<cobot::msg::SetPoseRequest>(request), std::max(left, 1000ms));
  if (!wire) {
    std::cerr << "cobotctl: robot '" << a.robot << "' publishes status but did not answer the pose request\n";
    return cobot::kExitError;
  }
  const auto reply = cobot::dds::fromWire<cobot::SetPoseReply>(*wire);
  (reply.status == cobot::ReplyStatus::Success ? std::cout : std::cerr)
      << cobot::cobotctl::formatSetPoseReply(reply, told, c.json);
  return cobot::exitCodeFor(reply.status);
}

int runSolve(const Common& c, const std::string& file) {
  std::ifstream in(file);
  if (!in) return invalid("cannot open problem file '" + file + "'");
  std::stringstream text;
  text << in.rdbuf();
  return cobot::cobotctl::solveProblemText(text.str(), std::cout, std::cerr, c.json);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cobotctl: the command-line client of the CoBot fleet.\n"
      "Exit codes: 0 success, 1 error, 2 invalid input, 3 infeasible, 4 no server, 5 unauthorized, "
      "6 not found.\n"
      "Times: ISO 8601 (2026-12-12T14:30, UTC unless an offset is given) or relative to the fleet's "
      "clock (+10m, +1h30m, now)."};
  app.require_subcommand(1);
  app.fallthrough();  // global options may follow the verb: `cobotctl places --json`
  Common c;
  // A person's command line runs as that person's identity (cobot-keys --client NAME).
  const char* user = std::getenv("USER");
  cobot::dds::addDdsOptions(app, c.dds, user && cobot::dds::topics::validTopicPart(user) ? user : "");
  app.add_option("--timeout", c.timeout_s, "seconds to wait for the server")->capture_default_str();
  app.add_flag("--json", c.json, "print JSON instead of text");
  app.add_option("--map", c.map_file, "building map (YAML)")->capture_default_str();
  app.add_option("--user", c.user, "sign in as this user for this one command (instead of `cobotctl login`)")
      ->envname("COBOT_USER");
  app.add_option("--password-file", c.password_file,
                 "the password for --user or login: this file's first line (\"-\": standard input); "
                 "default: typed at the terminal")
      ->envname("COBOT_PASSWORD_FILE");

  std::string login_name;
  auto* login = app.add_subcommand("login", "sign in; the token is kept 0600 in the config folder, one per domain");
  login->add_option("name", login_name, "user name (default: --user)");
  auto* logout = app.add_subcommand("logout", "sign out: the server revokes the token, the file is removed");
  auto* hash_password = app.add_subcommand(
      "hash-password", "print the argon2id hash of a password, for `password_hash:` in a users file (offline)");

  auto* ping = app.add_subcommand("ping", "check that a cobot-server answers on the domain (exit 4 if none)");
  auto* places = app.add_subcommand("places", "list the map's places");

  BookArgs b;
  auto* book = app.add_subcommand("book", "book a task");
  book->add_option("type", b.type, "GoToLocation, DeliverObject, DeliverMessage, Telepresence, MultiObjectDeliver")
      ->required();
  book->add_option("--to", b.to, "destination place (room number, name or alias)");
  book->add_option("--from", b.from, "DeliverObject: where the object is picked up");
  book->add_option("--object", b.object, "DeliverObject: the object");
  book->add_option("--message", b.message, "DeliverMessage: the message");
  book->add_option("--stop", b.stops, "MultiObjectDeliver: pickup:PLACE:OBJECT or dropoff:PLACE:OBJECT (repeat)");
  book->add_option("--start", b.start, "window start (default: now)");
  book->add_option("--end", b.end, "window end, the task must be done by then (default: start + 1h)");
  book->add_flag("--now", b.now, "NEW_TASK_NOW: start now on --robot, preempting its current task if allowed");
  book->add_flag("--after-current", b.after_current, "NEW_TASK_LATER: on --robot after its current task");
  book->add_option("--robot", b.robot, "the robot for --now / --after-current");
  book->add_option("--owner", b.owner, "who the task is for (default: you; someone else: administrators only)");
  book->add_option("--email", b.email, "the owner's email address");
  book->add_option("--priority", b.priority, "1 (low) .. 10 (high)")->capture_default_str();

  cobot::TaskId cancel_id = 0;
  std::string cancel_robot, cancel_as;
  auto* cancel = app.add_subcommand("cancel", "cancel a task (its owner or an administrator only)");
  cancel->add_option("id", cancel_id, "task id (or 0 with --robot: its current task)");
  cancel->add_option("--robot", cancel_robot, "cancel the current task of this robot");
  cancel->add_option("--as", cancel_as, "no longer taken: a cancel is decided on the signed-in user");

  std::string filter_robot, filter_status;
  auto* tasks = app.add_subcommand("tasks", "list tasks");
  tasks->add_option("--robot", filter_robot, "only this robot's tasks");
  tasks->add_option("--status", filter_status, "only tasks with this status");

  std::string schedule_robot;
  auto* schedule = app.add_subcommand("schedule", "print the robots' schedules (or one robot's)");
  schedule->add_option("robot", schedule_robot, "robot id");
  std::string schedule_svg;
  schedule->add_option("--svg", schedule_svg, "also draw the schedules as a Gantt chart (SVG) to this file");
  auto* status = app.add_subcommand("status", "print every robot's live status");
  auto* users = app.add_subcommand("users", "list the users the server knows, or change them (administrators)");
  UserArgs ua;
  auto* users_add = users->add_subcommand("add", "add a user (administrators); the password is asked for");
  users_add->add_option("name", ua.name, "user name")->required();
  users_add->add_option("--email", ua.email, "email address")->required();
  users_add->add_flag("--administrator,--admin", ua.administrator, "an administrator");
  auto* users_remove = users->add_subcommand("remove", "remove a user and revoke their tokens (administrators)");
  users_remove->add_option("name", ua.name, "user name")->required();
  auto* users_passwd = users->add_subcommand("passwd", "set a password: your own, or anyone's (administrators)");
  users_passwd->add_option("name", ua.name, "user name (default: you)");
  auto* users_role = users->add_subcommand("role", "make a user a user or an administrator (administrators)");
  users_role->add_option("name", ua.name, "user name")->required();
  users_role->add_option("role", ua.role, "user or administrator")->required();
  auto* users_pin =
      users->add_subcommand("pin", "set the PIN that cancels your tasks at a robot's dialog (policy pin)");
  users_pin->add_option("name", ua.name, "user name (default: you; someone else: administrators)");
  users_pin->add_flag("--clear", ua.clear, "remove the PIN");
  for (auto* sub : {users_add, users_passwd, users_pin})
    sub->add_option("--secret-file", ua.secret_file,
                    "the new password or PIN: this file's first line (\"-\": standard input); default: typed twice");
  std::string audit_since;
  auto* audit =
      app.add_subcommand("audit", "the audit log: cancels, refusals, sign-ins, user changes (administrators)");
  audit->add_option("--since", audit_since, "entries from this time on (ISO 8601, or epoch ms)");
  std::string problem_file;
  auto* solve = app.add_subcommand("solve",
                                   "solve a scheduling problem file offline and print the schedule (or why none fits "
                                   "and the offer; --json: as JSON)");
  solve->add_option("file", problem_file, "problem JSON (see server/scheduling/README.md)")->required();

  std::string talk_robot, talk_text, talk_as = "cobotctl";
  bool talk_new = false;
  auto* say = app.add_subcommand("say",
                                 "say one utterance to a robot and print its reply: it continues this speaker's "
                                 "conversation, or starts one when the robot is free");
  say->add_option("robot", talk_robot, "robot id")->required();
  say->add_option("text", talk_text, "what to say")->required();
  say->add_option("--as", talk_as, "speaker id: the conversation's (another speaker's words wait their turn)")
      ->capture_default_str();
  say->add_flag("--new", talk_new, "press the Speak button first: a new conversation");
  auto* interrupt = app.add_subcommand("interrupt", "press a robot's Speak button and print what it says");
  interrupt->add_option("robot", talk_robot, "robot id")->required();
  interrupt->add_option("--as", talk_as, "speaker id")->capture_default_str();
  auto* dialog = app.add_subcommand("dialog", "an interactive conversation with a robot in the terminal");
  dialog->add_option("robot", talk_robot, "robot id")->required();
  dialog->add_option("--as", talk_as, "speaker id")->capture_default_str();

  PoseArgs pose_args;
  auto* pose = app.add_subcommand(
      "pose",
      "tell a robot where it is (a place, or x y theta_deg on the map); it localizes again from there and "
      "a navigation in progress replans. Waits for the robot's status (exit 6 if it is not seen).");
  pose->add_option("robot", pose_args.robot, "robot id")->required();
  pose->add_option("where", pose_args.where, "a place (id, name or alias), or X Y THETA_DEG (m, m, degrees)")
      ->expected(1, 3)
      ->type_name("PLACE|X Y THETA_DEG")
      ->required();
  pose->add_option("--sigma-xy", pose_args.sigma_xy, "metres the position may be off (default: the robot's own)");
  pose->add_option("--sigma-deg", pose_args.sigma_deg, "degrees the heading may be off (default: the robot's own)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : cobot::kExitInvalid;
  }

  try {
    if (*ping) return runPing(c);
    if (*login) return runLogin(c, login_name);
    if (*logout) return runLogout(c);
    if (*hash_password) return runHashPassword(c);
    if (*users_add) return runUserChange(c, cobot::UserOp::Add, ua);
    if (*users_remove) return runUserChange(c, cobot::UserOp::Remove, ua);
    if (*users_passwd) return runUserChange(c, cobot::UserOp::Password, ua);
    if (*users_role) return runUserChange(c, cobot::UserOp::Role, ua);
    if (*users_pin) return runUserChange(c, cobot::UserOp::Pin, ua);
    if (*audit) return runAudit(c, audit_since);
    if (*places) return runPlaces(c);
    if (*book) return runBook(c, b);
    if (*cancel) return runCancel(c, cancel_id, cancel_robot, cancel_as);
    if (*tasks) return runQuery(c, cobot::QueryKind::Tasks, filter_robot, filter_status);
    if (*users) return runQuery(c, cobot::QueryKind::Users, "", "");
    if (*schedule) return runSchedule(c, schedule_robot, schedule_svg);
    if (*status) return runStatus(c);
    if (*solve) return runSolve(c, problem_file);
    if (*say) return runTalk(c, talk_robot, talk_as, talk_text, talk_new, false);
    if (*interrupt) return runTalk(c, talk_robot, talk_as, "", true, false);
    if (*dialog) return runTalk(c, talk_robot, talk_as, "", true, true);
    if (*pose) return runPose(c, pose_args);
  } catch (const cobot::cobotctl::CredentialError& e) {
    std::cerr << "cobotctl: " << e.what() << "\n";
    return cobot::kExitInvalid;
  } catch (const std::exception& e) {
    std::cerr << "cobotctl: " << e.what() << "\n";
    return cobot::kExitError;
  }
  return cobot::kExitError;
}
