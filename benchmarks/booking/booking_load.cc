// Booking load over DDS (issue 7): starts a real cobot-server (its real SQLite database in a
// fresh temporary folder) on the given domain, then K concurrent clients -- threads, each with
// its own DDS participant and FleetClient -- book window tasks as fast as the replies come,
// until the schedule holds --tasks open tasks. Reports sustained bookings/s and reply latency
// p50/p99/max, overall and per band of schedule size, for each client count; then checks with
// a tasks query that nothing was lost or duplicated (count == accepted, ids distinct).
// Loopback only, bounded in count (--tasks per run) and time (--time-limit per run).
//
//   COBOT_DOMAIN=91 build/benchmarks/booking_load --clients 1,4,16 --tasks 200 --robots 10
#include "common/dds/fleet_client.h"
#include "common/dds/options.h"
#include "common/time.h"

#include <CLI/CLI.hpp>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Steady = std::chrono::steady_clock;

struct Sample {
  int index = 0;          // the booking's place in the run = open tasks when it was sent
  double latency_ms = 0;  // request written -> reply received
  cobot::ReplyStatus status = cobot::ReplyStatus::Error;
  cobot::TaskId task_id = 0;
  bool replied = false;
};

struct Stats {
  std::size_t n = 0;
  double p50 = 0, p99 = 0, max = 0;
};

Stats stats(std::vector<double> ms) {
  Stats s;
  s.n = ms.size();
  if (ms.empty()) return s;
  std::sort(ms.begin(), ms.end());
  const auto at = [&](double q) { return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * static_cast<double>(ms.size())))]; };
  s.p50 = at(0.50);
  s.p99 = at(0.99);
  s.max = ms.back();
  return s;
}

// cobot-server in a child process, stopped with SIGTERM when this goes away.
class Server {
 public:
  Server(const fs::path& binary, const fs::path& data_dir, const std::vector<std::string>& robots) {
    std::vector<std::string> argv = {binary.string(), "--data-dir", data_dir.string(), "--log-level", "warn"};
    for (const auto& r : robots) argv.insert(argv.end(), {"--robot", r});
    fs::create_directories(data_dir);
    const fs::path log = data_dir / "server.out";
    pid_ = ::fork();
    if (pid_ == 0) {
      const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(out, 1);
      ::dup2(out, 2);
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~Server() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 200; ++i) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(50ms);
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }

 private:
  pid_t pid_ = -1;
};

struct RunResult {
  int clients = 0;
  double seconds = 0;
  std::size_t accepted = 0, refused = 0, unanswered = 0;
  std::size_t stored = 0, distinct = 0;  // tasks the server holds; distinct task ids in replies
  std::size_t lost = 0, extra = 0;        // accepted but not stored; stored but never accepted
  std::vector<Sample> samples;
};

RunResult runOnce(const cobot::dds::DdsOptions& dds, const fs::path& server_bin, const fs::path& data_dir,
                  const std::vector<std::string>& robots, int clients, int tasks, std::chrono::seconds limit) {
  RunResult result;
  result.clients = clients;
  Server server(server_bin, data_dir, robots);

  // Every client has its own participant, as separate processes would.
  std::vector<std::unique_ptr<cobot::dds::Node>> nodes;
  std::vector<std::unique_ptr<cobot::dds::FleetClient>> fleet;
  for (int c = 0; c < clients; ++c) {
    nodes.push_back(std::make_unique<cobot::dds::Node>(dds, "booking-load-" + std::to_string(c)));
    fleet.push_back(std::make_unique<cobot::dds::FleetClient>(*nodes.back(), "load" + std::to_string(c)));
  }
  // Every client pings until answered before the clock starts: a fresh participant's first
  // requests can be lost until the server's readers have matched its writers.
  std::optional<cobot::QueryReply> pong;
  for (auto& f : fleet) {
    pong.reset();
    for (int attempt = 0; attempt < 60 && !pong; ++attempt)
      if (f->waitForServer(500ms)) pong = f->query({.kind = cobot::QueryKind::Ping}, 500ms);
    if (!pong) throw std::runtime_error("cobot-server does not answer; see " + (data_dir / "server.out").string());
  }

  const char* places[] = {"7401", "7402", "7403", "7404", "7405", "7406", "7407", "7408", "7409", "7410",
                          "7411", "7412", "7413", "7414", "7415", "7416", "7417", "7418", "7419", "7420"};
  const cobot::TimeMs window_start = pong->server_time;
  std::atomic<int> next{0};
  std::mutex mutex;
  const auto begin = Steady::now();
  const auto deadline = begin + limit;
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      for (int i; (i = next++) < tasks && Steady::now() < deadline;) {
        cobot::BookingRequest request;
        cobot::Task& t = request.task;
        t.type = cobot::TaskType::GoToLocation;
        t.destination = places[i % std::size(places)];
        t.owner_name = "load" + std::to_string(c);
        t.owner_email = "load@example.org";
        // Wide windows: every booking fits, the schedule only grows.
        t.window_start = window_start;
        t.window_end = window_start + 12 * cobot::kHourMs;
        const auto sent = Steady::now();
        const auto reply = fleet[c]->book(request, 10s);
        Sample s;
        s.index = i;
        s.latency_ms = std::chrono::duration<double, std::milli>(Steady::now() - sent).count();
        s.replied = reply.has_value();
        if (reply) {
          s.status = reply->status;
          s.task_id = reply->task_id;
        }
        std::lock_guard lock(mutex);
        result.samples.push_back(s);
      }
    });
  }
  for (auto& t : threads) t.join();
  result.seconds = std::chrono::duration<double>(Steady::now() - begin).count();

  std::set<cobot::TaskId> ids;
  for (const auto& s : result.samples) {
    if (!s.replied) ++result.unanswered;
    else if (s.status == cobot::ReplyStatus::Success) {
      ++result.accepted;
      ids.insert(s.task_id);
    } else {
      ++result.refused;
    }
  }
  result.distinct = ids.size();
  const auto listed = fleet[0]->query({.kind = cobot::QueryKind::Tasks}, 30s);
  if (!listed) throw std::runtime_error("no reply to the final tasks query");
  result.stored = listed->tasks.size();
  std::set<cobot::TaskId> stored;
  for (const auto& t : listed->tasks) stored.insert(t.id);
  for (auto id : ids) result.lost += !stored.count(id);
  for (auto id : stored) result.extra += !ids.count(id);
  return result;
}

bool good(const RunResult& r) {
  return r.stored == r.accepted && r.distinct == r.accepted && r.lost == 0 && r.extra == 0 && r.unanswered == 0;
}

void print(const RunResult& r, int band) {
  std::vector<double> all;
  for (const auto& s : r.samples)
    if (s.replied) all.push_back(s.latency_ms);
  const Stats total = stats(all);
  std::printf("clients %2d: %4zu accepted, %zu refused, %zu unanswered in %.2f s = %7.1f bookings/s; "
              "latency p50 %6.2f ms  p99 %6.2f ms  max %6.2f ms; stored %zu, lost %zu, extra %zu -> %s\n",
              r.clients, r.accepted, r.refused, r.unanswered, r.seconds, static_cast<double>(r.accepted) / r.seconds,
              total.p50, total.p99, total.max, r.stored, r.lost, r.extra, good(r) ? "nothing lost or duplicated" : "MISMATCH");
  int highest = 0;
  for (const auto& s : r.samples) highest = std::max(highest, s.index);
  for (int from = 0; from <= highest; from += band) {
    std::vector<double> ms;
    for (const auto& s : r.samples)
      if (s.replied && s.index >= from && s.index < from + band) ms.push_back(s.latency_ms);
    const Stats b = stats(ms);
    std::printf("    open tasks %3d..%3d: p50 %6.2f ms  p99 %6.2f ms  max %6.2f ms  (%zu)\n", from, from + band - 1,
                b.p50, b.p99, b.max, b.n);
  }
}

std::vector<int> parseList(const std::string& text) {
  std::vector<int> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(std::stoi(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"booking_load: concurrent DDS clients booking against a real cobot-server"};
  cobot::dds::DdsOptions dds;
  cobot::dds::addDdsOptions(app, dds);
  std::string clients_text = "1,4,16";
  int tasks = 200, robots = 10, band = 50, limit_s = 60;
  fs::path server_bin = fs::canonical("/proc/self/exe").parent_path().parent_path() / "bin" / "cobot-server";
  fs::path work = fs::temp_directory_path() / ("cobot_booking_load_" + std::to_string(::getpid()));
  app.add_option("--clients", clients_text, "client counts to run, comma-separated")->capture_default_str();
  app.add_option("--tasks", tasks, "bookings per run (the schedule grows from 0 to this)")->capture_default_str();
  app.add_option("--robots", robots, "robots of the fleet (1..20)")->capture_default_str()->check(CLI::Range(1, 20));
  app.add_option("--band", band, "report latency per this many open tasks")->capture_default_str();
  app.add_option("--time-limit", limit_s, "seconds per run at most")->capture_default_str();
  app.add_option("--server", server_bin, "cobot-server binary")->capture_default_str();
  app.add_option("--work", work, "folder for the runs' databases (removed afterwards)");
  CLI11_PARSE(app, argc, argv);

  const char* starts[] = {"elevator", "lobby", "7401", "7402", "7410", "7420", "7430", "7403", "7404", "7405",
                          "7406", "7407", "7408", "7409", "7411", "7412", "7413", "7414", "7415", "7416"};
  std::vector<std::string> fleet;
  for (int r = 0; r < robots; ++r) fleet.push_back("cobot" + std::to_string(r + 1) + "@" + starts[r]);

  std::printf("booking load: domain %d, %d robots, %d bookings per run, server %s\n", dds.domain, robots, tasks,
              server_bin.c_str());
  bool ok = true;
  try {
    for (int clients : parseList(clients_text)) {
      const auto result = runOnce(dds, server_bin, work / ("clients" + std::to_string(clients)), fleet, clients, tasks,
                                  std::chrono::seconds(limit_s));
      print(result, band);
      ok = ok && good(result);
    }
  } catch (const std::exception& e) {
    std::cerr << "booking_load: " << e.what() << "\n";
    return 1;
  }
  fs::remove_all(work);
  return ok ? 0 : 1;
}
