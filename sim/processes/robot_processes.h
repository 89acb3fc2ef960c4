// The robot processes cobot-sim owns with --spawn-robots: one child process per robot, started
// with its command line, killed with SIGKILL (a scenario's stop_robot: a crash, not a clean
// exit) and started again (restart_robot). Every child still running is terminated when this
// object goes away, and a child dies with cobot-sim (PR_SET_PDEATHSIG).
#pragma once

#include <sys/types.h>
#include <map>
#include <string>
#include <vector>

namespace cobot::sim {

class RobotProcesses {
 public:
  explicit RobotProcesses(std::string executable);
  ~RobotProcesses();
  RobotProcesses(const RobotProcesses&) = delete;
  RobotProcesses& operator=(const RobotProcesses&) = delete;

  // The arguments (after the executable) that every start of this robot's process gets.
  void add(const std::string& robot, std::vector<std::string> args);
  // Starts the robot's process with `extra` arguments unless it runs; throws
  // std::runtime_error when it cannot.
  void start(const std::string& robot, const std::vector<std::string>& extra = {});
  // SIGKILL and reap; nothing when it does not run.
  void kill(const std::string& robot);
  bool running(const std::string& robot);
  // SIGTERM to every child, SIGKILL to those still there after `grace_ms`.
  void stopAll(int grace_ms = 3000);

 private:
  struct Child {
    std::vector<std::string> args;
    pid_t pid = -1;
  };
  std::string executable_;
  std::map<std::string, Child> children_;
};

}  // namespace cobot::sim
