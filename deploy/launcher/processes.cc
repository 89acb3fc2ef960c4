#include "deploy/launcher/processes.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace cobot::deploy {

PosixProcesses::PosixProcesses(const std::vector<std::string>& names, std::FILE* out) : out_(out) {
  for (const auto& n : names) width_ = std::max(width_, static_cast<int>(n.size()));
  dev_null_ = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (dev_null_ < 0) throw std::runtime_error(std::string("cannot open /dev/null: ") + std::strerror(errno));
}

PosixProcesses::~PosixProcesses() {
  for (auto& [fd, stream] : streams_) ::close(fd);
  for (auto& [name, fd] : logs_) ::close(fd);
  ::close(dev_null_);
}

void PosixProcesses::openLog(const std::string& name, const std::filesystem::path& file) {
  if (logs_.count(name)) return;
  std::filesystem::create_directories(file.parent_path());
  const int fd = ::open(file.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open log file " + file.string() + ": " + std::strerror(errno));
  logs_[name] = fd;
}

std::optional<int> PosixProcesses::spawn(const ProcessSpec& spec) {
  if (spec.argv.empty()) return std::nullopt;
  if (!spec.log_file.empty()) openLog(spec.name, spec.log_file);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return std::nullopt;
  // Everything the child needs is made before fork(): after it only async-signal-safe calls.
  std::vector<char*> argv;
  for (const auto& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return std::nullopt;
  }
  if (pid == 0) {
    // Its own group: the terminal's Ctrl-C reaches only the launcher, which stops everything in order.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(1);
    ::dup2(dev_null_, 0);
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    // Fast DDS sockets, shared memory and the lock file stay with the launcher.
    ::close_range(3, ~0U, 0);
    sigset_t all;
    sigemptyset(&all);
    ::sigprocmask(SIG_SETMASK, &all, nullptr);
    ::signal(SIGPIPE, SIG_DFL);
    ::execvp(argv[0], argv.data());
    const char* why = std::strerror(errno);
    const char* what = "cannot run ";
    [[maybe_unused]] auto n = ::write(2, what, std::strlen(what));
    n = ::write(2, argv[0], std::strlen(argv[0]));
    n = ::write(2, ": ", 2);
    n = ::write(2, why, std::strlen(why));
    n = ::write(2, "\n", 1);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here, so that a signal right after spawn() reaches the group
  ::close(fds[1]);
  streams_[fds[0]] = Stream{spec.name, {}};
  return pid;
}

void PosixProcesses::signal(int pid, Signal signal) {
  if (pid <= 0) return;
  const int sig = signal == Signal::Kill ? SIGKILL : SIGTERM;
  if (::kill(-pid, sig) != 0) ::kill(pid, sig);
}

std::vector<std::pair<int, ExitStatus>> PosixProcesses::reap() {
  std::vector<std::pair<int, ExitStatus>> out;
  int status = 0;
  pid_t pid;
  while ((pid = ::waitpid(-1, &status, WNOHANG)) > 0) {
    ExitStatus e;
    if (WIFEXITED(status)) e.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
    out.emplace_back(pid, e);
  }
  return out;
}

void PosixProcesses::pump(std::chrono::milliseconds timeout, int wake_fd) {
  std::vector<pollfd> fds;
  for (const auto& [fd, stream] : streams_) fds.push_back({fd, POLLIN, 0});
  if (wake_fd >= 0) fds.push_back({wake_fd, POLLIN, 0});
  const int ready = ::poll(fds.data(), fds.size(), static_cast<int>(std::max<long>(timeout.count(), 0)));
  if (ready <= 0) return;
  for (const auto& p : fds) {
    if (p.fd == wake_fd || !(p.revents & (POLLIN | POLLHUP | POLLERR))) continue;
    auto it = streams_.find(p.fd);
    char buffer[4096];
    const ssize_t n = ::read(p.fd, buffer, sizeof buffer);
    if (n > 0) {
      it->second.partial.append(buffer, static_cast<std::size_t>(n));
      forward(it->second, false);
    } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
      forward(it->second, true);
      ::close(p.fd);
      streams_.erase(it);
    }
  }
}

void PosixProcesses::forward(Stream& stream, bool eof) {
  std::size_t begin = 0;
  for (std::size_t end; (end = stream.partial.find('\n', begin)) != std::string::npos; begin = end + 1)
    print(stream.name, stream.partial.substr(begin, end - begin));
  stream.partial.erase(0, begin);
  // A process that never ends its line (a progress bar) is still shown, in pieces.
  if ((eof || stream.partial.size() > 16384) && !stream.partial.empty()) {
    print(stream.name, stream.partial);
    stream.partial.clear();
  }
}

void PosixProcesses::print(const std::string& name, const std::string& line) {
  std::fprintf(out_, "%-*s | %s\n", width_, name.c_str(), line.c_str());
  std::fflush(out_);
  if (auto it = logs_.find(name); it != logs_.end()) {
    const std::string text = line + "\n";
    [[maybe_unused]] auto n = ::write(it->second, text.data(), text.size());
  }
}

}  // namespace cobot::deploy
