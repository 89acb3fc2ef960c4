// The running launcher's state file (launcher.json in the fleet's data dir): what `up` writes
// after every change and what `status` reads and prints as a table, like `docker-compose ps`.
#pragma once

#include "common/time.h"
#include "deploy/launcher/supervisor.h"

#include <optional>
#include <string>
#include <vector>

namespace cobot::deploy {

struct LauncherState {
  struct Process {
    std::string name;
    int pid = 0;
    std::string state;  // toString(ProcessState)
    int restarts = 0;
    TimeMs started_at = 0;  // wall time of the current run, 0 when not running
    std::string last_exit;  // describe(ExitStatus), empty if it never ended
  };
  int launcher_pid = 0;
  std::string fleet;  // the fleet file
  std::string name;
  int domain = 0;
  std::string profile;
  TimeMs updated_at = 0;  // wall time
  std::vector<Process> processes;
};

// The supervisor's processes with their times moved from its steady clock to wall time.
std::vector<LauncherState::Process> snapshot(const std::vector<ProcessStatus>& status, TimeMs steady_now,
                                             TimeMs wall_now);

std::string toJson(const LauncherState& state);
// nullopt when the text is not a state file.
std::optional<LauncherState> parseState(const std::string& json);

// The table `status` prints: one line per process with pid, state, restarts and uptime.
// `launcher_alive` false marks the state as left over from a launcher that is gone.
std::string formatStatus(const LauncherState& state, TimeMs wall_now, bool launcher_alive);

// "45s", "12m03s", "2h05m".
std::string formatUptime(TimeMs ms);

}  // namespace cobot::deploy
