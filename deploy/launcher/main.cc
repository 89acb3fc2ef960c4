// cobot-launch: brings a fleet up from a fleet file the way docker-compose brings up containers.
// Flags -> fleet file -> process plan -> Supervisor (pure) driven by real processes and DDS
// readiness probes -> run until Ctrl-C, SIGTERM or `cobot-launch down`.
#include "common/config.h"
#include "common/dds/options.h"
#include "common/map.h"
#include "common/time.h"
#include "deploy/launcher/dds/readiness.h"
#include "deploy/launcher/fleet.h"
#include "deploy/launcher/plan.h"
#include "deploy/launcher/processes.h"
#include "deploy/launcher/state.h"
#include "deploy/launcher/supervisor.h"
#include "server/config.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

namespace {

namespace fs = std::filesystem;
using namespace cobot::deploy;
using cobot::TimeMs;

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitConfig = 2;
constexpr int kExitNotRunning = 3;

TimeMs steadyMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

TimeMs wallMs() { return cobot::SystemClock().now(); }

struct Args {
  std::string fleet_file;
  std::string data_dir;  // overrides the fleet file's
  std::optional<int> domain;
  std::string bin_dir;
  bool json = false;
  double timeout_s = 30;
};

cobot::deploy::FleetDefaults defaults() {
  return {.domain = cobot::dds::defaultDdsOptions().domain,
          .data_root = cobot::server::defaultDataDir(),
          .map = cobot::defaultMapPath()};
}

Fleet loadFleetArgs(const Args& args) {
  Fleet fleet = loadFleet(args.fleet_file, defaults());
  if (!args.data_dir.empty()) fleet.data_dir = fs::absolute(args.data_dir);
  if (args.domain) fleet.dds.domain = *args.domain;
  return fleet;
}

// --data-dir when given, else the fleet file's.
fs::path dataDirOf(const Args& args) {
  if (!args.data_dir.empty()) return fs::absolute(args.data_dir);
  if (args.fleet_file.empty()) throw cobot::ConfigError("give a fleet file or --data-dir");
  return loadFleetArgs(args).data_dir;
}

Binaries binaries(const Args& args) {
  Binaries b;
  if (!args.bin_dir.empty())
    b.dir = args.bin_dir;
  else if (const char* env = std::getenv("COBOT_BIN_DIR"); env && *env)
    b.dir = env;
  else
    b.dir = fs::read_symlink("/proc/self/exe").parent_path();
  return b;
}

// The executable `argv0` names: a path, or a name looked up on PATH.
bool runnable(const std::string& argv0) {
  if (argv0.find('/') != std::string::npos) return ::access(argv0.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && ::access((fs::path(dir) / argv0).c_str(), X_OK) == 0) return true;
  return false;
}

// The pid file is locked for as long as a launcher runs on the data dir.
class PidLock {
 public:
  explicit PidLock(const fs::path& file) : fd_(::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ < 0) throw std::runtime_error("cannot open " + file.string() + ": " + std::strerror(errno));
  }
  ~PidLock() { ::close(fd_); }
  bool tryLock() { return ::flock(fd_, LOCK_EX | LOCK_NB) == 0; }
  void unlock() { ::flock(fd_, LOCK_UN); }
  void writePid() {
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size()))
      throw std::runtime_error("cannot write the pid file");
  }
  int readPid() const {
    char text[32] = {};
    const ssize_t n = ::pread(fd_, text, sizeof text - 1, 0);
    return n > 0 ? std::atoi(text) : 0;
  }

 private:
  int fd_;
};

// True (and the launcher's pid) when a launcher holds the data dir's lock.
std::optional<int> runningLauncher(const FleetPaths& paths) {
  if (!fs::exists(paths.pidFile())) return std::nullopt;
  PidLock lock(paths.pidFile());
  if (lock.tryLock()) {
    lock.unlock();
    return std::nullopt;
  }
  return lock.readPid();
}

std::atomic<int> g_stop_requests{0};
int g_wake_pipe[2] = {-1, -1};

void onSignal(int sig) {
  if (sig != SIGCHLD) ++g_stop_requests;
  const char byte = 1;
  [[maybe_unused]] auto n = ::write(g_wake_pipe[1], &byte, 1);
}

void installSignals() {
  if (::pipe2(g_wake_pipe, O_CLOEXEC | O_NONBLOCK) != 0) throw std::runtime_error("cannot create a pipe");
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGCHLD}) ::sigaction(sig, &action, nullptr);
  ::signal(SIGPIPE, SIG_IGN);
}

void drainWakePipe() {
  char buffer[64];
  while (::read(g_wake_pipe[0], buffer, sizeof buffer) > 0) {}
}

void writeState(const FleetPaths& paths, const Fleet& fleet, const Supervisor& supervisor) {
  LauncherState state{.launcher_pid = ::getpid(),
                      .fleet = fleet.source.string(),
                      .name = fleet.name,
                      .domain = fleet.dds.domain,
                      .profile = fleet.dds.profile,
                      .updated_at = wallMs(),
                      .processes = snapshot(supervisor.status(), steadyMs(), wallMs())};
  const fs::path tmp = paths.stateFile().string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << toJson(state) << "\n";
  }
  fs::rename(tmp, paths.stateFile());
}

int runUp(const Args& args) {
  Fleet fleet = loadFleetArgs(args);
  const auto specs = planFleet(fleet, binaries(args));
  for (const auto& spec : specs)
    if (!runnable(spec.argv[0])) {
      std::cerr << "cobot-launch: " << spec.name << ": cannot run '" << spec.argv[0]
                << "' (not built, or not installed)\n";
      return kExitError;
    }
  const FleetPaths paths(fleet.data_dir);
  fs::create_directories(paths.logDir());
  PidLock lock(paths.pidFile());
  if (!lock.tryLock()) {
    std::cerr << "cobot-launch: a launcher already runs fleet '" << fleet.name << "' in " << fleet.data_dir.string()
              << " (pid " << lock.readPid() << "); `cobot-launch down` stops it\n";
    return kExitError;
  }
  lock.writePid();
  installSignals();
  // Set here, the environment reaches every child and the launcher's own participant.
  for (const auto& [name, value] : fleetEnvironment(fleet)) ::setenv(name.c_str(), value.c_str(), 1);

  const std::string self = "launch";
  std::vector<std::string> names{self};
  for (const auto& s : specs) names.push_back(s.name);
  PosixProcesses processes(names, stdout);
  processes.openLog(self, paths.logFile(self));
  Supervisor supervisor(specs, fleet.restart, processes);
  processes.print(self, "fleet '" + fleet.name + "' from " + fleet.source.string() + " on DDS domain " +
                            std::to_string(fleet.dds.domain) + " (profile " + fleet.dds.profile + "), data in " +
                            fleet.data_dir.string());

  cobot::dds::DdsOptions dds = cobot::dds::defaultDdsOptions();
  dds.domain = fleet.dds.domain;
  dds.profile = fleet.dds.profile;
  if (!fleet.dds.profiles_file.empty()) dds.profiles_file = fleet.dds.profiles_file.string();
  if (!fleet.dds.keys.empty()) {
    dds.keys_dir = fleet.dds.keys.string();
    dds.identity = "launcher";
  }
  // Made on first need: with a discovery server, after the server has been started.
  std::unique_ptr<ReadinessProbes> probes;

  int handled_stops = 0;
  bool state_dirty = true;
  while (true) {
    const TimeMs now = steadyMs();
    drainWakePipe();
    for (; handled_stops < g_stop_requests; ++handled_stops) supervisor.stop(now);
    for (const auto& [pid, status] : processes.reap()) supervisor.exited(pid, status, now);
    const auto& status = supervisor.status();
    for (std::size_t i = 0; i < status.size(); ++i) {
      if (status[i].state != ProcessState::Starting) continue;
      const auto& spec = supervisor.specs()[i];
      if (spec.readiness != Readiness::Started && !probes) {
        std::vector<std::string> robots;
        for (const auto& s : supervisor.specs())
          if (s.readiness == Readiness::RobotStatus) robots.push_back(s.robot_id);
        probes = std::make_unique<ReadinessProbes>(dds, robots, steadyMs);
      }
      if (spec.readiness == Readiness::Started || probes->ready(spec, status[i].started_at))
        supervisor.ready(spec.name, now);
    }
    const TimeMs next = supervisor.tick(now);
    for (const auto& e : supervisor.takeEvents()) {
      processes.print(self, e.process + ": " + e.text);
      state_dirty = true;
    }
    if (state_dirty) writeState(paths, fleet, supervisor);
    state_dirty = false;
    if (supervisor.finished()) break;
    // Readiness is polled, so never sleep long while something is starting.
    processes.pump(std::chrono::milliseconds(std::clamp<TimeMs>(next - steadyMs(), 0, 100)), g_wake_pipe[0]);
  }
  // What the processes wrote last (a pipe a grandchild still holds is given up after a second).
  for (const TimeMs until = steadyMs() + 1000; processes.hasOpenStreams() && steadyMs() < until;)
    processes.pump(std::chrono::milliseconds(100));
  processes.print(self, "fleet '" + fleet.name + "' is down");
  probes.reset();
  fs::remove(paths.pidFile());
  return kExitOk;
}

int runDown(const Args& args) {
  const FleetPaths paths(dataDirOf(args));
  const auto pid = runningLauncher(paths);
  if (!pid || *pid <= 0) {
    std::cout << "no launcher runs in " << paths.data_dir.string() << "\n";
    return kExitOk;
  }
  ::kill(*pid, SIGTERM);
  const TimeMs deadline = steadyMs() + static_cast<TimeMs>(args.timeout_s * 1000);
  bool forced = false;
  while (runningLauncher(paths)) {
    if (steadyMs() > deadline) {
      if (forced) {
        std::cerr << "cobot-launch: the launcher (pid " << *pid << ") did not stop\n";
        return kExitError;
      }
      // A second SIGTERM makes the launcher SIGKILL what is left, like a second Ctrl-C.
      ::kill(*pid, SIGTERM);
      forced = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::cout << "fleet in " << paths.data_dir.string() << " is down\n";
  return kExitOk;
}

int runStatus(const Args& args) {
  const FleetPaths paths(dataDirOf(args));
  const bool alive = runningLauncher(paths).has_value();
  std::ifstream in(paths.stateFile());
  std::stringstream text;
  text << in.rdbuf();
  const auto state = parseState(text.str());
  if (args.json) {
    std::cout << "{\"running\": " << (alive ? "true" : "false")
              << ", \"state\": " << (state ? toJson(*state) : std::string("null")) << "}\n";
  } else if (!state) {
    std::cout << "no fleet has run in " << paths.data_dir.string() << "\n";
  } else {
    std::cout << formatStatus(*state, wallMs(), alive);
  }
  return alive ? kExitOk : kExitNotRunning;
}

int runConfig(const Args& args) {
  const Fleet fleet = loadFleetArgs(args);
  std::cout << "# fleet '" << fleet.name << "', data in " << fleet.data_dir.string() << "\n";
  for (const auto& [name, value] : fleetEnvironment(fleet))
    std::cout << "# environment: " << name << "=" << value << "\n";
  for (const auto& spec : planFleet(fleet, binaries(args))) {
    std::cout << spec.name << ":";
    if (!spec.after.empty()) {
      std::cout << " (after";
      for (const auto& a : spec.after) std::cout << " " << a;
      std::cout << ")";
    }
    std::cout << "\n  " << commandLine(spec.argv) << "\n";
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cobot-launch: brings a CoBot fleet up from a fleet file (deploy/fleet/README.md), like "
      "docker-compose: starts each process once the ones before it are ready, prefixes and collects "
      "their logs, restarts crashed ones with back-off, and stops everything on Ctrl-C or `down`."};
  app.require_subcommand(1);
  Args args;
  auto fleetOption = [&](CLI::App* sub, bool required) {
    auto* o = sub->add_option("fleet", args.fleet_file, "fleet file (YAML)");
    if (required)
      o->required()->check(CLI::ExistingFile);
    else
      o->check(CLI::ExistingFile);
    sub->add_option("--data-dir", args.data_dir, "the fleet's data dir (default: the fleet file's data_dir)");
  };
  auto* up = app.add_subcommand("up", "start the fleet and supervise it until Ctrl-C, SIGTERM or `down`");
  fleetOption(up, true);
  up->add_option("--domain", args.domain, "DDS domain id (default: the fleet file's, else $COBOT_DOMAIN, else 0)")
      ->check(CLI::Range(0, 232));
  up->add_option("--bin-dir", args.bin_dir,
                 "folder of cobot-server, cobot-sim, cobot-robot (default: "
                 "$COBOT_BIN_DIR, else the launcher's own)");
  auto* down = app.add_subcommand("down", "stop the fleet a launcher runs (SIGTERM, SIGKILL after the grace period)");
  fleetOption(down, false);
  down->add_option("--timeout", args.timeout_s, "seconds to wait before forcing it")->capture_default_str();
  auto* status = app.add_subcommand("status", "what runs: process, pid, state, restarts, uptime (exit 3: no launcher)");
  fleetOption(status, false);
  status->add_flag("--json", args.json, "print the state as JSON");
  auto* config = app.add_subcommand("config", "check the fleet file and print each process's command line");
  fleetOption(config, true);
  config->add_option("--domain", args.domain, "DDS domain id")->check(CLI::Range(0, 232));
  config->add_option("--bin-dir", args.bin_dir, "folder of the fleet's executables");
  CLI11_PARSE(app, argc, argv);

  try {
    if (up->parsed()) return runUp(args);
    if (down->parsed()) return runDown(args);
    if (status->parsed()) return runStatus(args);
    return runConfig(args);
  } catch (const cobot::ConfigError& e) {
    std::cerr << "cobot-launch: " << e.what() << "\n";
    return kExitConfig;
  } catch (const std::exception& e) {
    std::cerr << "cobot-launch: " << e.what() << "\n";
    return kExitError;
  }
}
