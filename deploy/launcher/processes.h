// Real processes for the Supervisor (POSIX): each one is forked into a process group of its
// own, with stdin on /dev/null and stdout and stderr on a pipe, and dies with the launcher.
// Every line it writes goes to the launcher's stdout as "name | line" and to its log file.
#pragma once

#include "deploy/launcher/supervisor.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace cobot::deploy {

class PosixProcesses final : public ProcessControl {
 public:
  // `names`: every process name (and the launcher's own prefix), to align the prefixes.
  PosixProcesses(const std::vector<std::string>& names, std::FILE* out);
  ~PosixProcesses() override;
  PosixProcesses(const PosixProcesses&) = delete;
  PosixProcesses& operator=(const PosixProcesses&) = delete;

  std::optional<int> spawn(const ProcessSpec& spec) override;
  // To the whole process group, so that what a process started goes too.
  void signal(int pid, Signal signal) override;

  // The children that ended since the last call (never blocks).
  std::vector<std::pair<int, ExitStatus>> reap();
  // Waits up to `timeout` for output (or for `wake_fd` to be readable) and forwards whole lines.
  void pump(std::chrono::milliseconds timeout, int wake_fd = -1);
  // True while some pipe is still open (a process, or something it started, may still write).
  bool hasOpenStreams() const { return !streams_.empty(); }
  // Appends what `name` prints to `file` from now on (spawn() opens each process's own).
  void openLog(const std::string& name, const std::filesystem::path& file);
  // One line under `name`: on stdout with the prefix, in its log file without.
  void print(const std::string& name, const std::string& line);

 private:
  struct Stream {
    std::string name;
    std::string partial;
  };
  void forward(Stream& stream, bool eof);

  std::FILE* out_;
  int width_ = 0;
  int dev_null_ = -1;
  std::map<int, Stream> streams_;    // read end of each child's pipe
  std::map<std::string, int> logs_;  // per process, kept open across restarts
};

}  // namespace cobot::deploy
