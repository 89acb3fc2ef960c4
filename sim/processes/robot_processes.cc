#include "sim/processes/robot_processes.h"

#include "common/log.h"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace cobot::sim {

RobotProcesses::RobotProcesses(std::string executable) : executable_(std::move(executable)) {}

RobotProcesses::~RobotProcesses() { stopAll(); }

void RobotProcesses::add(const std::string& robot, std::vector<std::string> args) {
  children_[robot].args = std::move(args);
}

bool RobotProcesses::running(const std::string& robot) {
  auto it = children_.find(robot);
  if (it == children_.end() || it->second.pid <= 0) return false;
  if (::waitpid(it->second.pid, nullptr, WNOHANG) == it->second.pid) it->second.pid = -1;
  return it->second.pid > 0;
}

void RobotProcesses::start(const std::string& robot, const std::vector<std::string>& extra) {
  auto it = children_.find(robot);
  if (it == children_.end()) throw std::runtime_error("no process is configured for robot '" + robot + "'");
  if (running(robot)) return;
  std::vector<std::string> args = it->second.args;
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  argv.push_back(executable_.data());
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // The child must not outlive the simulator, even when the simulator is killed.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    ::execv(executable_.c_str(), argv.data());
    ::_exit(127);
  }
  it->second.pid = pid;
  log::info("started {} for robot '{}' (pid {})", executable_, robot, pid);
}

void RobotProcesses::kill(const std::string& robot) {
  if (!running(robot)) return;
  auto& child = children_.at(robot);
  ::kill(child.pid, SIGKILL);
  ::waitpid(child.pid, nullptr, 0);
  log::info("killed the process of robot '{}' (pid {})", robot, child.pid);
  child.pid = -1;
}

void RobotProcesses::stopAll(int grace_ms) {
  for (auto& [robot, child] : children_)
    if (running(robot)) ::kill(child.pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(grace_ms);
  for (auto& [robot, child] : children_) {
    while (running(robot) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(robot);
  }
}

}  // namespace cobot::sim
