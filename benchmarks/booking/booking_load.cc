// Booking load over DDS (issue 7): starts a real cobot-server (its real SQLite database in a
// fresh temporary folder) on the given domain, then K concurrent clients -- threads, each with
// its own DDS participant and FleetClient -- book window tasks as fast as the replies come,
// until the schedule holds --tasks open tasks. Reports sustained bookings/s and reply latency
// p50/p99/max, overall and per band of schedule size, for each client count and schedule size
// (--runs times each, with the load average of the machine before and after); then checks with
// a tasks query that nothing was lost or duplicated (count == accepted, ids distinct). Ends
// with a table of the median run of each (by bookings/s) and, with --svg DIR, two figures:
// DIR/booking_throughput.svg (bookings/s against clients, per schedule size) and
// DIR/booking_latency.svg (reply p50 and p99 against open tasks, per client count, for the
// largest schedule). Loopback only, bounded in count (--tasks per run) and time (--time-limit
// per run). --security both runs every configuration without and with DDS Security (the
// `secure` profile, keys made by deploy/cobot-keys for the server and one client identity per
// client), one after the other in the same run, so the table shows what security costs.
//
//   COBOT_DOMAIN=91 build/benchmarks/booking_load --clients 1,4,16 --tasks 200,1000 --robots 10 --runs 3 --svg DIR
//   COBOT_DOMAIN=91 build/benchmarks/booking_load --clients 1,16 --tasks 1000 --security both
#include "benchmarks/scheduling/svg_chart.h"
#include "common/dds/fleet_client.h"
#include "common/dds/options.h"
#include "common/time.h"
#include "tests/testing/accounts.h"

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
#include <fstream>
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
  const auto at = [&](double q) {
    return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * static_cast<double>(ms.size())))];
  };
  s.p50 = at(0.50);
  s.p99 = at(0.99);
  s.max = ms.back();
  return s;
}

// cobot-server in a child process, stopped with SIGTERM when this goes away.
class Server {
 public:
  Server(const fs::path& binary, const fs::path& data_dir, const std::vector<std::string>& robots,
         const cobot::dds::DdsOptions& dds, const std::vector<std::string>& extra) {
    std::vector<std::string> argv = {binary.string(), "--data-dir", data_dir.string(),          "--log-level",
                                     "warn",          "--domain",   std::to_string(dds.domain), "--profile",
                                     dds.profile};
    if (!dds.keys_dir.empty()) argv.insert(argv.end(), {"--keys", dds.keys_dir, "--identity", "server"});
    for (const auto& r : robots) argv.insert(argv.end(), {"--robot", r});
    argv.insert(argv.end(), extra.begin(), extra.end());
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

// The machine's 1-minute load average (/proc/loadavg): other work on the shared machine shows
// in the figures.
double loadAverage() {
  std::ifstream in("/proc/loadavg");
  double one = -1;
  in >> one;
  return one;
}

struct RunResult {
  bool secure = false;
  int clients = 0;
  int tasks = 0;
  double load_before = 0, load_after = 0;
  double seconds = 0;
  std::size_t accepted = 0, refused = 0, unanswered = 0;
  std::size_t stored = 0, distinct = 0;  // tasks the server holds; distinct task ids in replies
  std::size_t lost = 0, extra = 0;       // accepted but not stored; stored but never accepted
  std::vector<Sample> samples;
};

RunResult runOnce(const cobot::dds::DdsOptions& dds, const fs::path& server_bin, const fs::path& data_dir,
                  const std::vector<std::string>& robots, int clients, int tasks, std::chrono::seconds limit) {
  RunResult result;
  result.clients = clients;
  result.tasks = tasks;
  result.secure = !dds.keys_dir.empty();
  result.load_before = loadAverage();
  // Every client signs in as the test administrator (tests/testing/accounts.h) before the clock starts.
  const cobot::testing::TestAccounts accounts(data_dir / "accounts");
  Server server(server_bin, data_dir, robots, dds, accounts.serverArgs());

  // Every client has its own participant (and, secure, its own identity), as separate
  // processes would.
  std::vector<std::unique_ptr<cobot::dds::Node>> nodes;
  std::vector<std::unique_ptr<cobot::dds::FleetClient>> fleet;
  for (int c = 0; c < clients; ++c) {
    cobot::dds::DdsOptions mine = dds;
    mine.identity = "load" + std::to_string(c);
    nodes.push_back(std::make_unique<cobot::dds::Node>(mine, "booking-load-" + std::to_string(c)));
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
    if (!accounts.signIn(*f)) throw std::runtime_error("the test administrator's sign-in failed");
  }
  // ... and books once with a place that does not exist (refused, nothing stored): the ping
  // proves the query topics both ways, this the booking topics, whose first reply is otherwise
  // lost now and then (the server's writer had not matched the new reader yet) and only its
  // repeat, 250 ms later, would have been measured.
  for (auto& f : fleet) {
    cobot::BookingRequest warm_up;
    warm_up.task.type = cobot::TaskType::GoToLocation;
    warm_up.task.destination = "warm-up: no such place";
    warm_up.task.owner_name = "load";
    warm_up.task.window_start = pong->server_time;
    warm_up.task.window_end = pong->server_time + cobot::kHourMs;
    const auto refused = f->book(warm_up, 30s);
    if (!refused || refused->status != cobot::ReplyStatus::Invalid)
      throw std::runtime_error("the warm-up booking was not refused as invalid; see " +
                               (data_dir / "server.out").string());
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
    if (!s.replied)
      ++result.unanswered;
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
  result.load_after = loadAverage();
  return result;
}

bool good(const RunResult& r) {
  return r.stored == r.accepted && r.distinct == r.accepted && r.lost == 0 && r.extra == 0 && r.unanswered == 0;
}

double throughput(const RunResult& r) { return static_cast<double>(r.accepted) / r.seconds; }

Stats latency(const RunResult& r, int from = 0, int to = std::numeric_limits<int>::max()) {
  std::vector<double> ms;
  for (const auto& s : r.samples)
    if (s.replied && s.index >= from && s.index < to) ms.push_back(s.latency_ms);
  return stats(ms);
}

void print(const RunResult& r, int band) {
  const Stats total = latency(r);
  std::printf(
      "%s tasks %4d, clients %2d: %4zu accepted, %zu refused, %zu unanswered in %.2f s = %7.1f bookings/s; "
      "latency p50 %6.2f ms  p99 %6.2f ms  max %6.2f ms; stored %zu, lost %zu, extra %zu -> %s; "
      "load average %.2f -> %.2f\n",
      r.secure ? "secure  " : "loopback", r.tasks, r.clients, r.accepted, r.refused, r.unanswered, r.seconds,
      throughput(r), total.p50, total.p99, total.max, r.stored, r.lost, r.extra,
      good(r) ? "nothing lost or duplicated" : "MISMATCH", r.load_before, r.load_after);
  for (int from = 0; from < r.tasks; from += band) {
    const Stats b = latency(r, from, from + band);
    std::printf("    open tasks %3d..%3d: p50 %6.2f ms  p99 %6.2f ms  max %6.2f ms  (%zu)\n", from, from + band - 1,
                b.p50, b.p99, b.max, b.n);
  }
  std::fflush(stdout);
}

// The run of the middle throughput among repeats of one configuration.
const RunResult& median(std::vector<const RunResult*> runs) {
  std::sort(runs.begin(), runs.end(), [](auto* a, auto* b) { return throughput(*a) < throughput(*b); });
  return *runs[runs.size() / 2];
}

void writeFigures(const fs::path& dir, const std::vector<const RunResult*>& medians, int band) {
  namespace chart = cobot::scheduling::bench;
  fs::create_directories(dir);
  std::vector<chart::Series> rates;
  int largest = 0;
  for (const auto* r : medians) {
    largest = std::max(largest, r->tasks);
    const std::string name =
        std::to_string(r->tasks) + " bookings (open tasks 0.." + std::to_string(r->tasks - 1) + ")";
    if (rates.empty() || rates.back().name != name) rates.push_back({name, {}, {}});
    rates.back().x.push_back(r->clients);
    rates.back().y.push_back(throughput(*r));
  }
  chart::writeLineChart(dir / "booking_throughput.svg",
                        {"Durable bookings per second over DDS (median run; target 2000)", "concurrent clients",
                         "bookings/s", true, false},
                        rates);
  std::vector<chart::Series> lines;
  for (const auto* r : medians) {
    if (r->tasks != largest) continue;
    chart::Series p50{std::to_string(r->clients) + " clients p50", {}, {}};
    chart::Series p99{std::to_string(r->clients) + " clients p99", {}, {}};
    for (int from = 0; from < r->tasks; from += band) {
      const Stats b = latency(*r, from, from + band);
      if (b.n == 0) continue;
      p50.x.push_back(from + band / 2.0);
      p50.y.push_back(b.p50);
      p99.x.push_back(from + band / 2.0);
      p99.y.push_back(b.p99);
    }
    lines.push_back(p50);
    lines.push_back(p99);
  }
  chart::writeLineChart(dir / "booking_latency.svg",
                        {"Booking reply latency against open tasks (median run; target p99 5 ms)",
                         "open tasks when booked (band midpoint)", "ms", false, true},
                        lines);
  std::printf("figures: %s, %s\n", (dir / "booking_throughput.svg").c_str(), (dir / "booking_latency.svg").c_str());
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
  std::string clients_text = "1,4,16", tasks_text = "200";
  int robots = 10, band = 50, limit_s = 60, runs = 1;
  fs::path svg_dir;
  fs::path server_bin = fs::canonical("/proc/self/exe").parent_path().parent_path() / "bin" / "cobot-server";
  fs::path work = fs::temp_directory_path() / ("cobot_booking_load_" + std::to_string(::getpid()));
  app.add_option("--clients", clients_text, "client counts to run, comma-separated")->capture_default_str();
  app.add_option("--tasks", tasks_text,
                 "bookings per run (the schedule grows from 0 to this), comma-separated for "
                 "several schedule sizes")
      ->capture_default_str();
  app.add_option("--runs", runs, "runs of each client count and schedule size")
      ->capture_default_str()
      ->check(CLI::Range(1, 20));
  app.add_option("--svg", svg_dir, "write booking_throughput.svg and booking_latency.svg into this folder");
  app.add_option("--robots", robots, "robots of the fleet (1..20)")->capture_default_str()->check(CLI::Range(1, 20));
  app.add_option("--band", band, "report latency per this many open tasks")->capture_default_str();
  app.add_option("--time-limit", limit_s, "seconds per run at most")->capture_default_str();
  app.add_option("--server", server_bin, "cobot-server binary")->capture_default_str();
  app.add_option("--work", work, "folder for the runs' databases (removed afterwards)");
  std::string security = "off";
  app.add_option("--security", security, "off (the loopback profile), on (secure), or both, side by side")
      ->check(CLI::IsMember({"off", "on", "both"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::vector<cobot::dds::DdsOptions> buses;
  if (security != "on") {
    buses.push_back(dds);
    buses.back().profile = "loopback";
    buses.back().keys_dir.clear();
  }
  if (security != "off") {
    // The fleet's keys for this run: the server and a client identity per client.
    const fs::path keys = work / "keys";
    std::string identities = "--server server --client load0";
    for (int c = 1; c < 64; ++c) identities += ",load" + std::to_string(c);
    fs::create_directories(work);
    const std::string command = std::string(COBOT_SOURCE_DIR) + "/deploy/cobot-keys " + keys.string() + " " +
                                identities + " >" + (work / "keys.log").string() + " 2>&1";
    if (std::system(command.c_str()) != 0) {
      std::cerr << "booking_load: deploy/cobot-keys failed; see " << (work / "keys.log") << "\n";
      return 1;
    }
    buses.push_back(dds);
    buses.back().profile = "secure";
    buses.back().keys_dir = keys.string();
  }

  const char* starts[] = {"elevator", "lobby", "7401", "7402", "7410", "7420", "7430", "7403", "7404", "7405",
                          "7406",     "7407",  "7408", "7409", "7411", "7412", "7413", "7414", "7415", "7416"};
  std::vector<std::string> fleet;
  for (int r = 0; r < robots; ++r) fleet.push_back("cobot" + std::to_string(r + 1) + "@" + starts[r]);

  std::printf("booking load: domain %d, %d robots, bookings per run %s, clients %s, %d run(s) each, server %s\n",
              dds.domain, robots, tasks_text.c_str(), clients_text.c_str(), runs, server_bin.c_str());
  bool ok = true;
  std::vector<RunResult> results;
  std::vector<const RunResult*> medians;
  try {
    for (int tasks : parseList(tasks_text)) {
      for (int clients : parseList(clients_text)) {
        if (clients > 64) throw std::runtime_error("at most 64 clients");
        for (const auto& bus : buses) {
          for (int run = 1; run <= runs; ++run) {
            const std::string name = bus.profile + "_t" + std::to_string(tasks) + "_c" + std::to_string(clients) +
                                     "_r" + std::to_string(run);
            results.push_back(
                runOnce(bus, server_bin, work / name, fleet, clients, tasks, std::chrono::seconds(limit_s)));
            print(results.back(), band);
            ok = ok && good(results.back());
          }
        }
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "booking_load: " << e.what() << "\n";
    return 1;
  }
  // The runs of one configuration follow each other in `results`.
  for (std::size_t i = 0; i < results.size(); i += static_cast<std::size_t>(runs)) {
    std::vector<const RunResult*> repeats;
    for (int k = 0; k < runs; ++k) repeats.push_back(&results[i + static_cast<std::size_t>(k)]);
    medians.push_back(&median(repeats));
  }
  std::printf(
      "\nmedian of %d run(s) by bookings/s:\n"
      "| bus | bookings | clients | bookings/s | p50 ms | p99 ms | max ms | p50 first / last %d open | lost / "
      "duplicated | load avg |\n"
      "|-----|---------:|--------:|-----------:|-------:|-------:|-------:|--------------------:|------------------:|--"
      "-------:|\n",
      runs, band);
  for (const auto* r : medians) {
    const Stats all = latency(*r), first = latency(*r, 0, band), last = latency(*r, r->tasks - band, r->tasks);
    std::printf("| %s | %8d | %7d | %10.0f | %6.1f | %6.1f | %6.1f | %8.1f / %-8.1f | %8zu / %-6zu | %4.1f-%-4.1f |\n",
                r->secure ? "secure" : "loopback", r->tasks, r->clients, throughput(*r), all.p50, all.p99, all.max,
                first.p50, last.p50, r->lost, r->extra + (r->accepted - r->distinct), r->load_before, r->load_after);
  }
  if (!svg_dir.empty()) {
    // The figures are of one bus: the unsecured one when it ran (the table compares them).
    std::vector<const RunResult*> drawn;
    for (const auto* r : medians)
      if (r->secure == (security == "on")) drawn.push_back(r);
    writeFigures(svg_dir, drawn, band);
  }
  fs::remove_all(work);
  return ok ? 0 : 1;
}
