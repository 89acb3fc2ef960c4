// Fleet scale (issue 7): how many simulated robots, each with scan-matching localization and
// navigation running and busy with tasks, one machine holds at real time, and how fast the
// simulator runs (sim seconds per wall second) against the fleet's size.
//
// Every run starts the real processes on one DDS domain (loopback profile): cobot-server on the
// sim clock, the robots (cobot-robot --pose-source localization, --per-process robots in each
// process), then cobot-sim at the requested rate (0: as fast as it can). The benchmark's own
// participant (tests/testing/fleet_observer.h) follows the clock, books GoToLocation tasks (mode
// now, for each robot, the next place along a one-way loop through both corridors as soon as its
// last task ended) and watches robot status, task events and the simulator's ground truth (for
// evaluation only). After a warm-up it measures a window of sim time: achieved rate against the
// requested one, CPU per process from /proc, each robot's control ticks and scan processing (its
// self-measurement log lines, cobot-robot --stats-every), localization error (status pose against
// ground truth at the status's stamp), confidence, tasks completed and distance driven.
//
// "At real time" (printed with every run): the sim's achieved rate over the window is within 2 %
// of the requested one, every robot processed >= 95 % of the scans the simulator sent it within
// 100 ms of fleet time (cobot-robot's RobotConfig::scan_late_after) and started >= 95 % of its
// control ticks less than one tick period late, and every robot stayed localized (95th
// percentile position error <= 0.15 m, none above 0.5 m, never in mode lost).
//
//   COBOT_DOMAIN=93 build/benchmarks/fleet_scale --robots 1,2,5,10,20,30,50 --speedup 1,10,30 --out DIR
//
// Bounded: each run stops after its window or --run-limit wall seconds, the sweep at the first
// fleet size that clearly fails (achieved rate below 90 % of the requested one). Loopback only.
#include "benchmarks/scheduling/svg_chart.h"
#include "common/dds/options.h"
#include "common/map.h"
#include "common/time.h"
#include "robot/core/robot_controller.h"
#include "robot/core/self_measurement.h"
#include "sim/world/world.h"
#include "tests/testing/accounts.h"
#include "tests/testing/fleet_epoch.h"
#include "tests/testing/fleet_launch.h"
#include "tests/testing/fleet_observer.h"
#include "tests/testing/process.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Steady = std::chrono::steady_clock;
using cobot::TimeMs;

// Scans per fleet second: the laser cobot-sim gives every robot.
const double kScanHz = cobot::sim::RobotConfig{}.laser.rate_hz;
// A scan is on time when the robot localized it at most this long (fleet ms) after its stamp.
const TimeMs kScanOnTimeMs = cobot::robot::RobotConfig{}.scan_late_after;
constexpr double kStatsEvery = 5.0;      // fleet seconds between the robots' self-measurement lines
constexpr double kAskTimeout = 1.0;      // nobody answers "is this where you wanted me?": go on after 1 s
constexpr double kErrorP95Limit = 0.15;  // m: every robot's 95th-percentile position error at most this
constexpr double kErrorMaxLimit = 0.5;   // m: and no status further off
constexpr double kNearRobot = 1.5;       // m between robot centres: another robot in the laser's near view

struct Setup {
  cobot::dds::DdsOptions dds;
  fs::path bin;
  fs::path out;            // empty: run folders are temporary
  int per_process = 10;    // robots per cobot-robot process
  double warmup_s = 15;    // sim seconds after every robot has its first task
  double measure_s = 60;   // sim seconds measured
  double min_wall_s = 20;  // ... and at least this many wall seconds
  double run_limit_s = 300;
};

// ---- /proc ----

double processCpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(text.substr(close + 2));
  std::string f;
  double utime = 0, stime = 0;
  for (int i = 3; fields >> f; ++i) {  // field 3 is the state; 14 utime, 15 stime
    if (i == 14) utime = std::stod(f);
    if (i == 15) {
      stime = std::stod(f);
      break;
    }
  }
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

struct MachineCpu {
  double busy = 0, total = 0;  // clock ticks, all cores
};

MachineCpu machineCpu() {
  std::ifstream in("/proc/stat");
  std::string cpu;
  in >> cpu;
  MachineCpu m;
  double v;
  for (int i = 0; i < 10 && in >> v; ++i) {
    m.total += v;
    if (i != 3 && i != 4) m.busy += v;  // idle, iowait
  }
  return m;
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

double loadAverage1() {
  std::ifstream in("/proc/loadavg");
  double a = 0;
  in >> a;
  return a;
}

// ---- the fleet's places: a one-way loop ----

// The places along the south corridor from west to east (both sides, by x), then along the
// north corridor from east to west: consecutive destinations keep every robot going the same
// way round the floor, so robots mostly follow one another instead of meeting head-on.
std::vector<std::string> loopOfPlaces(const cobot::Map& map) {
  std::vector<const cobot::Place*> south, north;
  const double middle = 0.5 * (map.bounds().min.y() + map.bounds().max.y());
  for (const auto& p : map.places()) (p.pose.y < middle ? south : north).push_back(&p);
  std::sort(south.begin(), south.end(), [](auto* a, auto* b) { return a->pose.x < b->pose.x; });
  std::sort(north.begin(), north.end(), [](auto* a, auto* b) { return a->pose.x > b->pose.x; });
  std::vector<std::string> loop;
  for (auto* p : south) loop.push_back(p->id);
  for (auto* p : north) loop.push_back(p->id);
  return loop;
}

struct FleetPlan {
  std::vector<std::string> ids;
  std::vector<std::size_t> start;  // index into the loop
  std::size_t step = 1;            // loop places a robot moves on per task
};

FleetPlan planFleet(std::size_t loop_size, int robots) {
  FleetPlan plan;
  const double spacing = static_cast<double>(loop_size) / robots;
  plan.step = static_cast<std::size_t>(std::clamp(std::floor(spacing), 1.0, 4.0));
  for (int k = 0; k < robots; ++k) {
    plan.ids.push_back("cobot" + std::to_string(k + 1));
    plan.start.push_back(static_cast<std::size_t>(std::floor(k * spacing)) % loop_size);
  }
  return plan;
}

// ---- what the benchmark watches ----

struct RobotWatch {
  std::deque<cobot::sim::GroundTruth> truth;  // recent, oldest first
  std::deque<cobot::RobotStatus> pending;     // statuses newer than the latest truth
  std::vector<double> errors;                 // position error of statuses in the window, m
  double heading_error_max = 0;               // rad
  // Whether another robot was near (kNearRobot, by ground truth) when a status was judged: of
  // all of them, and of those off by more than kErrorP95Limit.
  int judged = 0, judged_near = 0, off = 0, off_near = 0;
  struct Worst {  // the status furthest off
    double error = 0;
    TimeMs stamp = 0;
    cobot::Pose2 estimate;
    cobot::Vec2 truth = cobot::Vec2::Zero();
    double confidence = 0;
  } worst;
  int statuses = 0, confident = 0, lost = 0;  // in the window
  double driven = 0;                          // m, in the window
  int truths = 0, moving = 0;                 // ground-truth samples in the window; of them moving
  int completed = 0, failed = 0;              // terminal task events in the window
  std::size_t next_place = 0;                 // loop index of the robot's next destination
  int booked = 0, refused = 0;
};

double angleDiff(double a, double b) { return std::remainder(a - b, 2.0 * std::numbers::pi); }

// The benchmark's measurements of the fleet, fed by the observer's callbacks (on the
// middleware's threads, hence the mutex); the benchmark's threads read it and note their bookings in it.
class FleetWatch {
 public:
  explicit FleetWatch(const FleetPlan& plan) {
    for (const auto& id : plan.ids) robots_[id];
  }

  // What the fleet observer (tests/testing/fleet_observer.h) hands this watch.
  cobot::testing::FleetObserverCallbacks callbacks() {
    return {.status = [this](const cobot::RobotStatus& s) { onStatus(s); },
            .task_event = [this](const cobot::TaskEvent& e) { onEvent(e); },
            .truth = [this](const cobot::sim::GroundTruth& g) { onTruth(g); }};
  }

  // Measure statuses, truth and events stamped within [from, to) (fleet time).
  void setWindow(TimeMs from, TimeMs to) {
    std::lock_guard lock(mutex_);
    from_ = from;
    to_ = to;
  }
  std::size_t robotsReporting() {
    std::lock_guard lock(mutex_);
    return reporting_.size();
  }
  // Robots whose task ended since the last call (each once per ended task).
  std::vector<std::string> takeFinished(std::chrono::milliseconds wait) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, wait, [&] { return !finished_.empty(); });
    return std::exchange(finished_, {});
  }
  template <typename F>
  void withRobot(const std::string& id, F f) {
    std::lock_guard lock(mutex_);
    f(robots_.at(id));
  }
  std::map<std::string, RobotWatch> snapshot() {
    std::lock_guard lock(mutex_);
    return robots_;
  }

 private:
  bool inWindow(TimeMs t) const { return t >= from_ && t < to_; }

  void onStatus(const cobot::RobotStatus& s) {
    std::lock_guard lock(mutex_);
    auto it = robots_.find(s.robot);
    if (it == robots_.end()) return;
    reporting_.insert(s.robot);
    RobotWatch& w = it->second;
    if (!inWindow(s.stamp)) return;
    ++w.statuses;
    if (s.pose_confidence >= 1.0) ++w.confident;
    if (s.mode == cobot::RobotMode::Lost) ++w.lost;
    w.pending.push_back(s);
    judge(w);
  }

  void onTruth(const cobot::sim::GroundTruth& g) {
    std::lock_guard lock(mutex_);
    auto it = robots_.find(g.robot_id);
    if (it == robots_.end()) return;
    RobotWatch& w = it->second;
    if (!w.truth.empty() && inWindow(g.stamp)) {
      const auto& last = w.truth.back();
      const double d = (g.pose.position() - last.pose.position()).norm();
      w.driven += d;
      ++w.truths;
      const double dt = static_cast<double>(g.stamp - last.stamp) / 1000.0;
      if (dt > 0 && d / dt > 0.05) ++w.moving;
    }
    w.truth.push_back(g);
    while (w.truth.size() > 50) w.truth.pop_front();
    judge(w);
  }

  // Statuses whose stamp the ground truth has passed: error against the truth interpolated there.
  void judge(RobotWatch& w) {
    while (!w.pending.empty() && !w.truth.empty() && w.pending.front().stamp <= w.truth.back().stamp) {
      const cobot::RobotStatus s = w.pending.front();
      w.pending.pop_front();
      const auto after =
          std::find_if(w.truth.begin(), w.truth.end(), [&](const auto& g) { return g.stamp >= s.stamp; });
      if (after == w.truth.begin()) continue;  // older than what we kept
      const auto& b = *after;
      const auto& a = *std::prev(after);
      const double f =
          b.stamp == a.stamp ? 1.0 : static_cast<double>(s.stamp - a.stamp) / static_cast<double>(b.stamp - a.stamp);
      const cobot::Vec2 truth = a.pose.position() + f * (b.pose.position() - a.pose.position());
      const double theta = a.pose.theta + f * angleDiff(b.pose.theta, a.pose.theta);
      const double error = (s.pose.position() - truth).norm();
      w.errors.push_back(error);
      if (error > w.worst.error) w.worst = {error, s.stamp, s.pose, truth, s.pose_confidence};
      const bool near = nearestOtherRobot(w, truth) < kNearRobot;
      ++w.judged;
      w.judged_near += near;
      if (error > kErrorP95Limit) {
        ++w.off;
        w.off_near += near;
      }
      w.heading_error_max = std::max(w.heading_error_max, std::abs(angleDiff(s.pose.theta, theta)));
    }
  }

  // Metres from `p` to the nearest other robot's latest ground truth.
  double nearestOtherRobot(const RobotWatch& self, const cobot::Vec2& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [id, other] : robots_)
      if (&other != &self && !other.truth.empty())
        best = std::min(best, (other.truth.back().pose.position() - p).norm());
    return best;
  }

  void onEvent(const cobot::TaskEvent& e) {
    const bool end = e.kind == cobot::TaskEventKind::Completed || e.kind == cobot::TaskEventKind::Failed ||
                     e.kind == cobot::TaskEventKind::Cancelled;
    if (!end) return;
    std::lock_guard lock(mutex_);
    auto it = robots_.find(e.robot);
    if (it == robots_.end()) return;
    if (inWindow(e.stamp)) {
      if (e.kind == cobot::TaskEventKind::Completed)
        ++it->second.completed;
      else
        ++it->second.failed;
    }
    finished_.push_back(e.robot);
    changed_.notify_all();
  }

  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, RobotWatch> robots_;
  std::set<std::string> reporting_;
  std::vector<std::string> finished_;
  TimeMs from_ = std::numeric_limits<TimeMs>::max(), to_ = std::numeric_limits<TimeMs>::max();
};

// ---- the robots' self-measurement lines ----

using cobot::robot::SelfMeasurement;

std::map<std::string, std::vector<SelfMeasurement>> readSelfMeasurement(const std::vector<fs::path>& logs) {
  std::map<std::string, std::vector<SelfMeasurement>> out;
  for (const auto& log : logs) {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);)
      if (auto m = cobot::robot::parseSelfMeasurement(line)) out[m->robot].push_back(*m);  // a cut-off line: none
  }
  return out;
}

// One robot's control and scan figures over the window, from its lines inside it.
struct RobotSelf {
  bool measured = false;
  double span_s = 0;
  long ticks = 0, late_ticks = 0, tick_late_max = 0;
  long scans = 0, on_time = 0, dropped = 0, age_max = 0;
  double expected_scans = 0, cpu_ms = 0, cpu_max_ms = 0;
};

RobotSelf windowOf(const std::vector<SelfMeasurement>& lines, TimeMs from, TimeMs to) {
  RobotSelf r;
  const SelfMeasurement* first = nullptr;
  const SelfMeasurement* last = nullptr;
  for (const auto& l : lines) {
    if (l.fleet_ms < from || l.fleet_ms > to) continue;
    if (!first) {
      first = &l;
      continue;
    }
    last = &l;
    r.tick_late_max = std::max(r.tick_late_max, l.tick_late_max_ms);
    r.age_max = std::max(r.age_max, l.scan_age_max_ms);
    r.cpu_max_ms = std::max(r.cpu_max_ms, l.scan_cpu_max_ms);
  }
  if (!first || !last) return r;
  r.measured = true;
  r.span_s = static_cast<double>(last->fleet_ms - first->fleet_ms) / 1000.0;
  r.ticks = last->ticks - first->ticks;
  r.late_ticks = last->late_ticks - first->late_ticks;
  r.scans = last->scans - first->scans;
  r.on_time = r.scans - (last->late_scans - first->late_scans);
  r.dropped = last->dropped_scans - first->dropped_scans;
  r.expected_scans = r.span_s * kScanHz;
  r.cpu_ms = last->scan_cpu_ms - first->scan_cpu_ms;
  return r;
}

// ---- one run ----

std::string rateText(double rate) {
  if (rate == 0) return "max";
  char text[32];
  std::snprintf(text, sizeof text, "%g", rate);
  return text;
}

struct RunResult {
  int robots = 0;
  double requested = 0;
  bool complete = false;  // the window was measured to its end
  double achieved = 0;    // sim s per wall s over the window
  double worst_5s = 0;    // lowest over any 5 wall seconds of the window
  double wall_s = 0, sim_s = 0;
  double cpu_sim = 0, cpu_server = 0, cpu_robots = 0, cpu_robot_proc_max = 0, cpu_self = 0;  // cores
  double machine_busy = 0;  // cores busy on the whole machine (other work included)
  std::string load_before, load_after;
  std::string worst_robot;  // the robot of err_p95_worst_robot, and its status furthest off
  RobotWatch::Worst worst;
  double load_peak = 0;
  int processes = 0;
  // Robots, worst over the fleet.
  double scans_on_time_min = 0, ticks_on_time_min = 0;
  double scans_on_time_mean = 0, tick_hz_mean = 0;
  double scans_processed = 0;  // scans localized / scans the simulator sent, whole fleet
  double scans_dropped = 0;    // scans stale by the robot's step with a newer one there / sent, whole fleet
  long age_max = 0, tick_late_max = 0;
  double scan_cpu_mean_ms = 0, scan_cpu_max_ms = 0;
  int unmeasured = 0;
  double err_p50 = 0, err_p95 = 0, err_max = 0, err_p95_worst_robot = 0, heading_max_deg = 0;
  double confident = 0;
  double near_share = 0, off_near_share = 0;  // statuses with a robot near; of those off by > kErrorP95Limit
  int off = 0;
  int lost_robots = 0;
  int completed = 0, failed = 0, refused = 0, idle_robots = 0;
  double driven_per_robot_min = 0, moving = 0;

  bool realTime() const {
    return complete && achieved >= 0.98 * requested && scans_on_time_min >= 0.95 && ticks_on_time_min >= 0.95 &&
           unmeasured == 0 && err_p95_worst_robot <= kErrorP95Limit && err_max <= kErrorMaxLimit && lost_robots == 0;
  }
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

std::string joined(const std::vector<std::string>& parts, const char* sep) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : sep) + p;
  return out;
}

RunResult runOnce(const Setup& setup, const cobot::Map& map, const std::vector<std::string>& loop, int n, double rate) {
  RunResult result;
  result.robots = n;
  result.requested = rate;
  const std::string tag = "n" + std::to_string(n) + "_rate" + rateText(rate);
  std::optional<cobot::testing::TempDir> temp;
  fs::path dir;
  if (setup.out.empty()) {
    temp.emplace("fleet_scale_" + tag);
    dir = temp->path();
  } else {
    dir = setup.out / "runs" / tag;
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  const FleetPlan plan = planFleet(loop.size(), n);
  cobot::testing::FleetLaunch launch{setup.dds, {}};
  for (int k = 0; k < n; ++k) launch.robots.push_back({plan.ids[k], loop[plan.start[k]]});

  std::vector<std::string> server_args = launch.serverArgs(dir / "server");
  server_args.insert(server_args.end(), {"--log-level", "warn"});
  // Free-running: the question is whether the robots keep up with the clock, not the other way.
  std::vector<std::string> sim_args = launch.simArgs(rate);
  sim_args.insert(sim_args.end(), {"--log-level", "warn", "--free-running"});
  // The observer books as the test administrator (tests/testing/accounts.h).
  const cobot::testing::TestAccounts accounts(dir / "accounts");
  for (const auto& a : accounts.serverArgs()) server_args.push_back(a);
  result.load_before = loadAverage();
  FleetWatch watch(plan);
  cobot::testing::FleetObserver observer(setup.dds, "fleet-scale", plan.ids, watch.callbacks());
  cobot::testing::ChildProcess server(setup.bin / "cobot-server", server_args, dir / "server.log");

  std::vector<std::unique_ptr<cobot::testing::ChildProcess>> robots;
  std::vector<fs::path> robot_logs;
  for (int first = 0; first < n; first += setup.per_process) {
    std::vector<std::string> ids, starts;
    for (int k = first; k < std::min(n, first + setup.per_process); ++k) {
      ids.push_back(plan.ids[k]);
      starts.push_back(loop[plan.start[k]]);
    }
    std::vector<std::string> robot_args{"--id",
                                        joined(ids, ","),
                                        "--start",
                                        joined(starts, ","),
                                        "--sim-clock",
                                        "--pose-source",
                                        "localization",
                                        "--stats-every",
                                        std::to_string(kStatsEvery),
                                        "--ask-timeout",
                                        std::to_string(kAskTimeout)};
    const auto bus = launch.ddsArgs();
    robot_args.insert(robot_args.end(), bus.begin(), bus.end());
    robot_logs.push_back(dir / ("robot-" + ids.front() + ".log"));
    robots.push_back(
        std::make_unique<cobot::testing::ChildProcess>(setup.bin / "cobot-robot", robot_args, robot_logs.back()));
  }
  result.processes = static_cast<int>(robots.size());
  cobot::testing::ChildProcess sim(setup.bin / "cobot-sim", sim_args, dir / "sim.log");

  const auto began = Steady::now();
  const auto limit =
      began + std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(setup.run_limit_s));
  auto alive = [&] {
    if (!server.running() || !sim.running()) return false;
    for (auto& r : robots)
      if (!r->running()) return false;
    return true;
  };
  auto fail = [&](const std::string& why) {
    std::printf("  %s: %s (logs in %s)\n", tag.c_str(), why.c_str(), dir.c_str());
    return result;
  };

  // Up: the server answers and every robot reports on a running clock.
  if (!observer.client().waitForServer(60s) || !observer.waitForClock(60s)) return fail("no server or no clock");
  if (!accounts.signIn(observer.client())) return fail("the test administrator's sign-in failed");
  while (watch.robotsReporting() < static_cast<std::size_t>(n)) {
    if (Steady::now() > limit || !alive()) return fail("not every robot reported");
    std::this_thread::sleep_for(100ms);
  }
  std::printf("  %s: %d robots up in %.1f s (%d processes)\n", tag.c_str(), n,
              std::chrono::duration<double>(Steady::now() - began).count(), result.processes);
  std::fflush(stdout);

  // Keep every robot busy: book its next place whenever its task ended.
  std::atomic<bool> stop_booking{false};
  auto book = [&](const std::string& id) {
    std::string to;
    watch.withRobot(id, [&](RobotWatch& w) { to = loop[w.next_place]; });
    cobot::BookingRequest request;
    request.mode = cobot::BookingMode::Now;
    request.robot = id;
    request.task.type = cobot::TaskType::GoToLocation;
    request.task.destination = to;
    request.task.owner_name = "fleet-scale";
    request.task.owner_email = "fleet-scale@example.org";
    const auto reply = observer.client().book(request, 10s);
    const bool ok = reply && reply->status == cobot::ReplyStatus::Success;
    watch.withRobot(id, [&](RobotWatch& w) {
      if (ok) {
        ++w.booked;
        w.next_place = (w.next_place + plan.step) % loop.size();
      } else {
        ++w.refused;
      }
    });
    return ok;
  };
  for (int k = 0; k < n; ++k)
    watch.withRobot(plan.ids[k], [&](RobotWatch& w) { w.next_place = (plan.start[k] + plan.step) % loop.size(); });
  std::thread booker([&] {
    std::deque<std::string> todo(plan.ids.begin(), plan.ids.end());
    while (!stop_booking) {
      for (auto& id : watch.takeFinished(todo.empty() ? 200ms : 0ms)) todo.push_back(id);
      if (todo.empty()) continue;
      const std::string id = todo.front();
      todo.pop_front();
      if (!book(id) && !stop_booking) {
        todo.push_back(id);  // refused (e.g. its last task still open): again shortly
        std::this_thread::sleep_for(100ms);
      }
    }
  });
  struct BookerStop {
    std::atomic<bool>& flag;
    std::thread& thread;
    ~BookerStop() {
      flag = true;
      thread.join();
    }
  } booker_stop{stop_booking, booker};

  const auto simAt = [&] { return observer.clock().now(); };
  const TimeMs warm_from = simAt();
  while (simAt() < warm_from + static_cast<TimeMs>(setup.warmup_s * 1000)) {
    if (Steady::now() > limit || !alive()) return fail("stopped during the warm-up");
    std::this_thread::sleep_for(100ms);
  }

  // The window.
  const TimeMs sim0 = simAt();
  const TimeMs sim_end = sim0 + static_cast<TimeMs>(setup.measure_s * 1000);
  watch.setWindow(sim0, sim_end);
  auto cpuOf = [&] {
    std::vector<double> c{processCpuSeconds(::getpid()), processCpuSeconds(sim.pid()), processCpuSeconds(server.pid())};
    for (auto& r : robots) c.push_back(processCpuSeconds(r->pid()));
    return c;
  };
  const auto cpu0 = cpuOf();
  const MachineCpu machine0 = machineCpu();
  const auto wall0 = Steady::now();
  std::vector<std::pair<double, TimeMs>> samples{{0.0, sim0}};
  auto next_progress = wall0 + 5s;
  while (true) {
    std::this_thread::sleep_for(250ms);
    const double w = std::chrono::duration<double>(Steady::now() - wall0).count();
    const TimeMs s = simAt();
    samples.emplace_back(w, s);
    result.load_peak = std::max(result.load_peak, loadAverage1());
    if (s >= sim_end && w >= setup.min_wall_s) {
      result.complete = true;
      break;
    }
    if (Steady::now() > limit || !alive()) break;
    if (Steady::now() >= next_progress) {
      next_progress += 5s;
      int done = 0;
      for (const auto& [id, r] : watch.snapshot()) done += r.completed;
      std::printf("    %s: wall %5.1f s, sim +%6.1f s (rate %.2f), %d tasks completed, load %.1f\n", tag.c_str(), w,
                  static_cast<double>(s - sim0) / 1000.0, static_cast<double>(s - sim0) / 1000.0 / w, done,
                  loadAverage1());
      std::fflush(stdout);
    }
  }
  const auto cpu1 = cpuOf();
  const MachineCpu machine1 = machineCpu();
  const TimeMs sim1 = std::min(simAt(), sim_end);
  result.wall_s = std::chrono::duration<double>(Steady::now() - wall0).count();
  result.sim_s = static_cast<double>(simAt() - sim0) / 1000.0;
  result.achieved = result.sim_s / result.wall_s;
  result.worst_5s = result.achieved;
  for (std::size_t i = 0, j = 0; i < samples.size(); ++i) {
    while (j < samples.size() && samples[j].first < samples[i].first + 5.0) ++j;
    if (j == samples.size()) break;
    result.worst_5s = std::min(result.worst_5s, static_cast<double>(samples[j].second - samples[i].second) / 1000.0 /
                                                    (samples[j].first - samples[i].first));
  }
  const double cores = 1.0 / result.wall_s;
  result.cpu_self = (cpu1[0] - cpu0[0]) * cores;
  result.cpu_sim = (cpu1[1] - cpu0[1]) * cores;
  result.cpu_server = (cpu1[2] - cpu0[2]) * cores;
  for (std::size_t i = 3; i < cpu1.size(); ++i) {
    result.cpu_robots += (cpu1[i] - cpu0[i]) * cores;
    result.cpu_robot_proc_max = std::max(result.cpu_robot_proc_max, (cpu1[i] - cpu0[i]) * cores);
  }
  result.machine_busy = (machine1.busy - machine0.busy) / (machine1.total - machine0.total) *
                        static_cast<double>(std::thread::hardware_concurrency());
  result.load_after = loadAverage();

  // Stop the fleet (the simulator first, so the robots see no more scans), then read the logs.
  stop_booking = true;
  sim.signal(SIGTERM);
  sim.waitExit(10s);
  for (auto& r : robots) r->signal(SIGTERM);
  for (auto& r : robots) r->waitExit(10s);
  server.signal(SIGTERM);
  server.waitExit(10s);

  const auto self = readSelfMeasurement(robot_logs);
  const auto watched = watch.snapshot();
  std::vector<double> all_errors;
  double scans_on = 0, scans_expected = 0, tick_hz = 0, scan_cpu = 0;
  long scans_done = 0, scans_dropped = 0;
  result.scans_on_time_min = result.ticks_on_time_min = 1.0;
  int measured = 0;
  long confident = 0, statuses = 0;
  double driven = 0;
  long truths = 0, moving = 0;
  long judged = 0, judged_near = 0, off_near = 0;
  for (const auto& id : plan.ids) {
    const auto it = self.find(id);
    const RobotSelf r = it == self.end() ? RobotSelf{} : windowOf(it->second, sim0, sim1);
    if (!r.measured || r.ticks == 0 || r.expected_scans <= 0) {
      ++result.unmeasured;
      result.scans_on_time_min = result.ticks_on_time_min = 0;
    } else {
      ++measured;
      const double scan_share = std::min(1.0, static_cast<double>(r.on_time) / r.expected_scans);
      const double tick_share = 1.0 - static_cast<double>(r.late_ticks) / static_cast<double>(r.ticks);
      result.scans_on_time_min = std::min(result.scans_on_time_min, scan_share);
      result.ticks_on_time_min = std::min(result.ticks_on_time_min, tick_share);
      scans_on += scan_share;
      tick_hz += static_cast<double>(r.ticks) / r.span_s;
      result.age_max = std::max(result.age_max, r.age_max);
      result.tick_late_max = std::max(result.tick_late_max, r.tick_late_max);
      scan_cpu += r.cpu_ms;
      scans_done += r.scans;
      scans_dropped += r.dropped;
      result.scan_cpu_max_ms = std::max(result.scan_cpu_max_ms, r.cpu_max_ms);
      scans_expected += r.expected_scans;
    }
    const RobotWatch& w = watched.at(id);
    all_errors.insert(all_errors.end(), w.errors.begin(), w.errors.end());
    const double p95 = w.errors.empty() ? 1e9 : quantile(w.errors, 0.95);
    if (p95 >= result.err_p95_worst_robot) {
      result.err_p95_worst_robot = p95;
      result.worst_robot = id;
      result.worst = w.worst;
    }
    result.heading_max_deg = std::max(result.heading_max_deg, w.heading_error_max * 180.0 / std::numbers::pi);
    confident += w.confident;
    statuses += w.statuses;
    result.lost_robots += w.lost > 0;
    judged += w.judged;
    judged_near += w.judged_near;
    result.off += w.off;
    off_near += w.off_near;
    result.completed += w.completed;
    result.failed += w.failed;
    result.refused += w.refused;
    result.idle_robots += w.completed == 0;
    driven += w.driven;
    truths += w.truths;
    moving += w.moving;
  }
  result.scans_processed = scans_expected > 0 ? static_cast<double>(scans_done) / scans_expected : 0;
  result.scans_dropped = scans_expected > 0 ? static_cast<double>(scans_dropped) / scans_expected : 0;
  result.scans_on_time_mean = measured ? scans_on / measured : 0;
  result.tick_hz_mean = measured ? tick_hz / measured : 0;
  result.scan_cpu_mean_ms = scans_done ? scan_cpu / static_cast<double>(scans_done) : 0;
  result.err_p50 = quantile(all_errors, 0.5);
  result.err_p95 = quantile(all_errors, 0.95);
  result.err_max = all_errors.empty() ? 1e9 : *std::max_element(all_errors.begin(), all_errors.end());
  result.confident = statuses ? static_cast<double>(confident) / static_cast<double>(statuses) : 0;
  result.near_share = judged ? static_cast<double>(judged_near) / static_cast<double>(judged) : 0;
  result.off_near_share = result.off ? static_cast<double>(off_near) / result.off : 0;
  const double window_min = static_cast<double>(sim1 - sim0) / 60000.0;
  result.driven_per_robot_min = window_min > 0 ? driven / n / window_min : 0;
  result.moving = truths ? static_cast<double>(moving) / static_cast<double>(truths) : 0;
  return result;
}

// A distance in metres, or "n/a" when nothing was measured (no status in the window).
std::string metres(double v) {
  if (!(v < 1e8)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", v);
  return text;
}

void printResult(const RunResult& r) {
  std::printf(
      "  => %d robots, rate %s: achieved %.3f (worst 5 s %.3f) over %.1f wall s%s; CPU cores: sim %.2f, "
      "server %.2f, robots %.2f (busiest process %.2f), benchmark %.2f; machine busy %.2f of %u; load %s -> %s\n",
      r.robots, rateText(r.requested).c_str(), r.achieved, r.worst_5s, r.wall_s, r.complete ? "" : " (INCOMPLETE)",
      r.cpu_sim, r.cpu_server, r.cpu_robots, r.cpu_robot_proc_max, r.cpu_self, r.machine_busy,
      std::thread::hardware_concurrency(), r.load_before.c_str(), r.load_after.c_str());
  std::printf(
      "     scans on time (localized within %ld ms): worst robot %.1f %%, mean %.1f %%, oldest %ld ms; "
      "ticks on time: worst robot %.1f %% (%.1f Hz mean, latest %ld ms late); localized %.1f %% of the scans "
      "sent, dropped %.1f %% (stale, a newer one had come); localization CPU per scan mean %.2f ms, "
      "max %.1f ms%s\n",
      static_cast<long>(kScanOnTimeMs), 100 * r.scans_on_time_min, 100 * r.scans_on_time_mean, r.age_max,
      100 * r.ticks_on_time_min, r.tick_hz_mean, r.tick_late_max, 100 * r.scans_processed, 100 * r.scans_dropped,
      r.scan_cpu_mean_ms, r.scan_cpu_max_ms,
      r.unmeasured ? (" (" + std::to_string(r.unmeasured) + " robots without measurement)").c_str() : "");
  std::printf(
      "     position error p50 %.3f m, p95 %.3f m (worst robot %s m), max %s m; heading max %.1f deg; "
      "confident %.1f %%; robots ever lost %d; another robot within %.1f m at %.0f %% of the statuses and at "
      "%.0f %% of the %d off by more than %.2f m\n",
      r.err_p50, r.err_p95, metres(r.err_p95_worst_robot).c_str(), metres(r.err_max).c_str(), r.heading_max_deg,
      100 * r.confident, r.lost_robots, kNearRobot, 100 * r.near_share, 100 * r.off_near_share, r.off, kErrorP95Limit);
  if (r.worst.error > kErrorP95Limit)
    std::printf(
        "     furthest off of the worst robot, %s: %.2f m at %.1f s of the run, estimate (%.2f, %.2f, %.0f deg) "
        "confidence %.1f, truth (%.2f, %.2f)\n",
        r.worst_robot.c_str(), r.worst.error, static_cast<double>(r.worst.stamp - cobot::testing::kFleetEpoch) / 1000.0,
        r.worst.estimate.x, r.worst.estimate.y, r.worst.estimate.theta * 180.0 / std::numbers::pi, r.worst.confidence,
        r.worst.truth.x(), r.worst.truth.y());
  std::printf(
      "     tasks completed %d, failed %d, refused bookings %d, robots with no task completed %d; driven %.1f m per "
      "robot per sim minute, moving %.0f %% of the time -> %s\n",
      r.completed, r.failed, r.refused, r.idle_robots, r.driven_per_robot_min, 100 * r.moving,
      r.realTime() ? "AT REAL TIME" : "not at real time");
  std::fflush(stdout);
}

void printTable(const std::vector<RunResult>& runs) {
  std::printf(
      "\n| robots | rate asked | achieved (worst 5 s) | CPU sim / server / robots / total | scans localized / dropped "
      "/ on time (worst robot) | ticks on time (worst robot) | loc. CPU/scan mean | pos. error p95 / worst robot p95 / "
      "max | confident | tasks done / failed | m/robot/min | load avg | real time |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|\n");
  for (const auto& r : runs)
    std::printf(
        "| %d | %s | %.3f (%.3f) | %.2f / %.2f / %.2f / %.2f | %.0f %% / %.1f %% / %.1f %% | %.1f %% | %.2f ms | %.3f "
        "/ %s / %s m | %.1f %% | %d / %d | %.1f | %s | %s |\n",
        r.robots, rateText(r.requested).c_str(), r.achieved, r.worst_5s, r.cpu_sim, r.cpu_server, r.cpu_robots,
        r.cpu_sim + r.cpu_server + r.cpu_robots + r.cpu_self, 100 * r.scans_processed, 100 * r.scans_dropped,
        100 * r.scans_on_time_min, 100 * r.ticks_on_time_min, r.scan_cpu_mean_ms, r.err_p95,
        metres(r.err_p95_worst_robot).c_str(), metres(r.err_max).c_str(), 100 * r.confident, r.completed, r.failed,
        r.driven_per_robot_min, r.load_after.c_str(), r.realTime() ? "yes" : "no");
  std::fflush(stdout);
}

std::vector<int> parseList(const std::string& text) {
  std::vector<int> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(std::stoi(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "fleet_scale: robots with localization and navigation at real time on this machine, and the "
      "simulator's speed-up against the fleet's size (real processes on loopback DDS)"};
  Setup setup;
  cobot::dds::addDdsOptions(app, setup.dds);
  std::string sizes_text = "1,2,5,10,20,30,50", speedup_text = "1,10,30";
  double rate = 1.0;
  setup.bin = fs::canonical("/proc/self/exe").parent_path().parent_path() / "bin";
  app.add_option("--robots", sizes_text, "fleet sizes at --rate, comma-separated (empty: none)")->capture_default_str();
  app.add_option("--rate", rate, "requested sim rate of that sweep")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--speedup", speedup_text,
                 "fleet sizes run at rate 0 (as fast as possible), comma-separated (empty: none)")
      ->capture_default_str();
  app.add_option("--per-process", setup.per_process, "robots per cobot-robot process")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  app.add_option("--warmup", setup.warmup_s, "sim seconds after start-up before measuring")->capture_default_str();
  app.add_option("--measure", setup.measure_s, "sim seconds measured per run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--min-wall", setup.min_wall_s, "wall seconds measured per run at least")->capture_default_str();
  app.add_option("--run-limit", setup.run_limit_s, "wall seconds per run at most, start-up included")
      ->capture_default_str();
  app.add_option("--bin", setup.bin, "folder of cobot-server, cobot-sim and cobot-robot")->capture_default_str();
  app.add_option("--out", setup.out, "write the plots and keep every run's logs here");
  bool keep_going = false;
  app.add_flag("--keep-going", keep_going, "do not stop the sweep at the first fleet size that clearly fails");
  CLI11_PARSE(app, argc, argv);

  auto loaded = cobot::loadMap(cobot::defaultMapPath());
  if (auto* error = std::get_if<cobot::MapError>(&loaded)) {
    std::cerr << "fleet_scale: " << error->message() << "\n";
    return 2;
  }
  const cobot::Map& map = std::get<cobot::Map>(loaded);
  const auto loop = loopOfPlaces(map);
  const auto sizes = parseList(sizes_text), speedups = parseList(speedup_text);
  for (int n : sizes)
    if (n < 1 || n > static_cast<int>(loop.size())) {
      std::cerr << "fleet_scale: --robots " << n << ": between 1 and " << loop.size() << " (one start place each)\n";
      return 2;
    }
  for (int n : speedups)
    if (n < 1 || n > static_cast<int>(loop.size())) {
      std::cerr << "fleet_scale: --speedup " << n << ": between 1 and " << loop.size() << "\n";
      return 2;
    }
  if (!setup.out.empty()) fs::create_directories(setup.out);

  std::printf(
      "fleet_scale: domain %d (profile %s), map '%s' (%zu places on the loop), %d robots per process, "
      "warm-up %.0f sim s, window %.0f sim s (>= %.0f wall s), %u cores, load average %s\n",
      setup.dds.domain, setup.dds.profile.c_str(), map.name().c_str(), loop.size(), setup.per_process, setup.warmup_s,
      setup.measure_s, setup.min_wall_s, std::thread::hardware_concurrency(), loadAverage().c_str());
  std::fflush(stdout);

  std::vector<RunResult> real_time, fast;
  try {
    for (int n : sizes) {
      std::printf("[rate %.1f] %d robots\n", rate, n);
      real_time.push_back(runOnce(setup, map, loop, n, rate));
      printResult(real_time.back());
      const auto& r = real_time.back();
      if (!keep_going && (!r.complete || r.achieved < 0.9 * rate)) {
        std::printf("  stopping the sweep: %d robots clearly fail rate %.1f\n", n, rate);
        break;
      }
    }
    for (int n : speedups) {
      std::printf("[rate max] %d robots\n", n);
      fast.push_back(runOnce(setup, map, loop, n, 0.0));
      printResult(fast.back());
    }
  } catch (const std::exception& e) {
    std::cerr << "fleet_scale: " << e.what() << "\n";
    return 1;
  }

  std::vector<RunResult> all = real_time;
  all.insert(all.end(), fast.begin(), fast.end());
  printTable(all);

  if (!setup.out.empty()) {
    namespace sb = cobot::scheduling::bench;
    if (!real_time.empty()) {
      sb::Series rtf{"achieved / requested rate"}, cores{"CPU cores used by the fleet (of 2)"},
          scans{"scans on time, worst robot (share)"};
      for (const auto& r : real_time) {
        rtf.x.push_back(r.robots);
        rtf.y.push_back(r.achieved / r.requested);
        cores.x.push_back(r.robots);
        cores.y.push_back(r.cpu_sim + r.cpu_server + r.cpu_robots);
        scans.x.push_back(r.robots);
        scans.y.push_back(r.scans_on_time_min);
      }
      sb::writeLineChart(setup.out / "fleet_realtime.svg",
                         {"Fleet at rate " + rateText(rate) + ": real-time factor and CPU against robots",
                          "robots (localization + navigation, busy with tasks)", "factor / share / cores"},
                         {rtf, cores, scans});
    }
    if (!fast.empty()) {
      sb::Series speed{"achieved sim rate (as fast as possible)"}, cores{"CPU cores used by the fleet (of 2)"},
          ticks{"control ticks per sim second / 20"};
      for (const auto& r : fast) {
        speed.x.push_back(r.robots);
        speed.y.push_back(std::max(r.achieved, 0.01));  // log axis
        cores.x.push_back(r.robots);
        cores.y.push_back(std::max(r.cpu_sim + r.cpu_server + r.cpu_robots, 0.01));
        ticks.x.push_back(r.robots);
        ticks.y.push_back(std::max(r.tick_hz_mean / 20.0, 0.01));
      }
      sb::writeLineChart(
          setup.out / "fleet_speedup.svg",
          {"Simulator speed-up (rate 0) against robots", "robots", "sim s per wall s / cores / share", false, true},
          {speed, cores, ticks});
    }
    std::printf("plots in %s\n", setup.out.c_str());
  }
  return 0;
}
