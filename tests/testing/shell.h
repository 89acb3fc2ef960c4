// Running a command line through the shell from a test: its exit code and what it printed.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace cobot::testing {

struct CommandResult {
  int code = -1;    // the exit code; -1 when it did not exit normally or could not start
  std::string out;  // stdout, and stderr too unless asked not to
};

inline CommandResult runCommand(const std::string& command, bool with_stderr = true) {
  CommandResult r;
  std::FILE* pipe = ::popen((with_stderr ? command + " 2>&1" : command).c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) r.out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace cobot::testing
