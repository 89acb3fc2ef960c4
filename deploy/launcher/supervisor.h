// The launcher's supervision loop as a pure state machine, like docker-compose's: it starts each
// process once the ones it waits for are ready, restarts a process that crashes after an
// exponential back-off, restarts one that never becomes ready, and on stop() sends SIGTERM to
// everything, then SIGKILL to what is left after a grace period.
//
// The caller owns time and processes: it passes `now` (milliseconds on any steady clock) to every
// call, starts and signals processes through ProcessControl, and reports what it observes
// (ready(), exited()). tick() returns when it next wants to be called.
#pragma once

#include "common/time.h"
#include "deploy/launcher/fleet.h"
#include "deploy/launcher/plan.h"

#include <optional>
#include <string>
#include <vector>

namespace cobot::deploy {

// The seam to the operating system: fork/exec and kill() in the launcher, a fake in tests.
class ProcessControl {
 public:
  enum class Signal { Terminate, Kill };
  virtual ~ProcessControl() = default;
  // Starts the process; its pid, or nullopt when it could not be started.
  virtual std::optional<int> spawn(const ProcessSpec& spec) = 0;
  virtual void signal(int pid, Signal signal) = 0;
};

struct ExitStatus {
  int code = 0;    // exit code when it exited
  int signal = 0;  // the signal that ended it, 0 if it exited
  bool failed() const { return code != 0 || signal != 0; }
};
std::string describe(const ExitStatus& status);  // "exit code 1", "killed by signal 9"

enum class ProcessState {
  Waiting,   // not started: waits for the processes it depends on
  Starting,  // started, not ready yet
  Running,   // ready
  Backoff,   // ended; restarts at restart_at
  Stopping,  // SIGTERM sent; SIGKILL at kill_at
  Stopped,   // ended after a stop
  Exited,    // ended on its own and is not restarted (policy)
};
const char* toString(ProcessState state);

struct ProcessStatus {
  std::string name;
  ProcessState state = ProcessState::Waiting;
  int pid = 0;            // 0 when not running
  int restarts = 0;       // how often it was started again
  TimeMs started_at = 0;  // of the current (or last) run
  TimeMs restart_at = 0;  // Backoff
  TimeMs kill_at = 0;     // Stopping
  std::optional<ExitStatus> last_exit;
};

// Something worth a log line: "server started (pid 12)", "cobot1 exited with code 1; restart in 2 s".
struct SupervisorEvent {
  TimeMs at = 0;
  std::string process;
  std::string text;
};

// The delay before restart number `failures` (1 for the first crash in a row): initial, doubled
// each time, at most backoff_max.
TimeMs backoffDelay(int failures, const RestartOptions& options);

class Supervisor {
 public:
  // Throws std::invalid_argument if a spec waits for a process that is not listed before it.
  Supervisor(std::vector<ProcessSpec> specs, RestartOptions options, ProcessControl& control);

  // The process `name` is ready (the caller probes readiness of Starting processes).
  void ready(const std::string& name, TimeMs now);
  // A process ended; unknown pids are ignored (already forgotten).
  void exited(int pid, ExitStatus status, TimeMs now);
  // Brings everything down. A second call (a second Ctrl-C) kills what is left at once.
  void stop(TimeMs now);

  // Starts, restarts and kills what is due; returns the next time it has something due
  // (at most `now + 1 s` later, so callers can also use it as a poll timeout).
  TimeMs tick(TimeMs now);

  bool stopping() const { return stopping_; }
  // Every process has ended (after stop(), or on its own with nothing left to restart).
  bool finished() const;
  const std::vector<ProcessStatus>& status() const { return status_; }
  const std::vector<ProcessSpec>& specs() const { return specs_; }
  // The events since the last call.
  std::vector<SupervisorEvent> takeEvents();

 private:
  bool dependenciesReady(std::size_t i) const;
  void start(std::size_t i, TimeMs now);
  void terminate(std::size_t i, TimeMs now, bool restart_after);
  void event(TimeMs at, const std::string& process, std::string text);

  struct Run {
    int failures = 0;            // failed runs in a row, for the back-off
    bool started_once = false;   // a later start is a restart
    bool restart_after = false;  // Stopping because it never became ready
    bool killed = false;         // SIGKILL sent
  };

  std::vector<ProcessSpec> specs_;
  RestartOptions options_;
  ProcessControl& control_;
  std::vector<ProcessStatus> status_;
  std::vector<Run> runs_;
  std::vector<SupervisorEvent> events_;
  bool stopping_ = false;
};

}  // namespace cobot::deploy
