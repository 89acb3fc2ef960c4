#include "deploy/launcher/supervisor.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace cobot::deploy {

namespace {

std::string seconds(TimeMs ms) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", static_cast<double>(ms) / 1000.0);
  return text;
}

}  // namespace

std::string describe(const ExitStatus& status) {
  if (status.signal != 0) return "killed by signal " + std::to_string(status.signal);
  return "exit code " + std::to_string(status.code);
}

const char* toString(ProcessState state) {
  switch (state) {
    case ProcessState::Waiting: return "waiting";
    case ProcessState::Starting: return "starting";
    case ProcessState::Running: return "running";
    case ProcessState::Backoff: return "backoff";
    case ProcessState::Stopping: return "stopping";
    case ProcessState::Stopped: return "stopped";
    case ProcessState::Exited: return "exited";
  }
  return "?";
}

TimeMs backoffDelay(int failures, const RestartOptions& options) {
  TimeMs delay = options.backoff_initial;
  for (int i = 1; i < failures && delay < options.backoff_max; ++i) delay *= 2;
  return std::min(delay, options.backoff_max);
}

Supervisor::Supervisor(std::vector<ProcessSpec> specs, RestartOptions options, ProcessControl& control)
    : specs_(std::move(specs)), options_(options), control_(control), runs_(specs_.size()) {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    for (const auto& dependency : specs_[i].after) {
      const bool earlier = std::any_of(specs_.begin(), specs_.begin() + static_cast<long>(i),
                                       [&](const ProcessSpec& s) { return s.name == dependency; });
      if (!earlier)
        throw std::invalid_argument("process '" + specs_[i].name + "' waits for '" + dependency +
                                    "', which is not listed before it");
    }
    status_.push_back({.name = specs_[i].name});
  }
}

bool Supervisor::dependenciesReady(std::size_t i) const {
  return std::all_of(specs_[i].after.begin(), specs_[i].after.end(), [&](const std::string& name) {
    return std::any_of(status_.begin(), status_.end(),
                       [&](const ProcessStatus& s) { return s.name == name && s.state == ProcessState::Running; });
  });
}

void Supervisor::start(std::size_t i, TimeMs now) {
  auto& s = status_[i];
  auto& run = runs_[i];
  if (run.started_once) ++s.restarts;
  run.started_once = true;
  run.restart_after = false;
  run.killed = false;
  s.started_at = now;
  if (auto pid = control_.spawn(specs_[i])) {
    s.pid = *pid;
    s.state = ProcessState::Starting;
    event(now, s.name, "started (pid " + std::to_string(*pid) + ")");
    return;
  }
  // Could not even start (a missing binary): back off like a crash rather than spin.
  s.pid = 0;
  ++run.failures;
  s.state = ProcessState::Backoff;
  s.restart_at = now + backoffDelay(run.failures, options_);
  event(now, s.name, "could not be started; retry in " + seconds(s.restart_at - now));
}

void Supervisor::terminate(std::size_t i, TimeMs now, bool restart_after) {
  auto& s = status_[i];
  control_.signal(s.pid, ProcessControl::Signal::Terminate);
  s.state = ProcessState::Stopping;
  s.kill_at = now + options_.stop_grace;
  runs_[i].restart_after = restart_after;
}

void Supervisor::ready(const std::string& name, TimeMs now) {
  for (auto& s : status_) {
    if (s.name != name || s.state != ProcessState::Starting) continue;
    s.state = ProcessState::Running;
    event(now, s.name, "ready after " + seconds(now - s.started_at));
  }
}

void Supervisor::exited(int pid, ExitStatus status, TimeMs now) {
  for (std::size_t i = 0; i < status_.size(); ++i) {
    auto& s = status_[i];
    auto& run = runs_[i];
    const bool alive =
        s.state == ProcessState::Starting || s.state == ProcessState::Running || s.state == ProcessState::Stopping;
    if (!alive || s.pid != pid || pid == 0) continue;
    s.pid = 0;
    s.last_exit = status;
    if (stopping_ || (s.state == ProcessState::Stopping && !run.restart_after)) {
      s.state = ProcessState::Stopped;
      event(now, s.name, "stopped (" + describe(status) + ")");
      return;
    }
    const bool restart = run.restart_after || options_.policy == RestartOptions::Policy::Always ||
                         (options_.policy == RestartOptions::Policy::OnFailure && status.failed());
    if (!restart) {
      s.state = ProcessState::Exited;
      event(now, s.name, "exited (" + describe(status) + "); not restarted");
      return;
    }
    // A run that lasted is not part of a crash loop: its crash starts the back-off afresh.
    if (now - s.started_at >= options_.stable_after) run.failures = 0;
    ++run.failures;
    s.state = ProcessState::Backoff;
    s.restart_at = now + backoffDelay(run.failures, options_);
    event(now, s.name,
          (run.restart_after ? "stopped (" : "exited (") + describe(status) + "); restart in " +
              seconds(s.restart_at - now));
    return;
  }
}

void Supervisor::stop(TimeMs now) {
  if (stopping_) {
    for (std::size_t i = 0; i < status_.size(); ++i)
      if (status_[i].state == ProcessState::Stopping && !runs_[i].killed) status_[i].kill_at = now;
    tick(now);
    return;
  }
  stopping_ = true;
  for (std::size_t i = 0; i < status_.size(); ++i) {
    auto& s = status_[i];
    switch (s.state) {
      case ProcessState::Waiting:
      case ProcessState::Backoff: s.state = ProcessState::Stopped; break;
      case ProcessState::Starting:
      case ProcessState::Running:
        terminate(i, now, false);
        event(now, s.name, "stopping (SIGTERM)");
        break;
      case ProcessState::Stopping: runs_[i].restart_after = false; break;
      case ProcessState::Stopped:
      case ProcessState::Exited: break;
    }
  }
}

TimeMs Supervisor::tick(TimeMs now) {
  TimeMs next = now + 1000;
  for (std::size_t i = 0; i < status_.size(); ++i) {
    auto& s = status_[i];
    if (!stopping_) {
      // Only a first start waits for the others: a restart goes ahead while they restart too.
      if (s.state == ProcessState::Waiting && dependenciesReady(i)) start(i, now);
      if (s.state == ProcessState::Backoff && now >= s.restart_at) start(i, now);
      if (s.state == ProcessState::Starting && now - s.started_at >= options_.ready_timeout) {
        event(now, s.name, "not ready after " + seconds(now - s.started_at) + "; restarting it");
        terminate(i, now, true);
      }
    }
    if (s.state == ProcessState::Stopping && !runs_[i].killed && now >= s.kill_at) {
      control_.signal(s.pid, ProcessControl::Signal::Kill);
      runs_[i].killed = true;
      event(now, s.name, "still running; SIGKILL");
    }
    if (s.state == ProcessState::Backoff) next = std::min(next, s.restart_at);
    if (s.state == ProcessState::Starting) next = std::min(next, s.started_at + options_.ready_timeout);
    if (s.state == ProcessState::Stopping && !runs_[i].killed) next = std::min(next, s.kill_at);
  }
  return next;
}

bool Supervisor::finished() const {
  return std::all_of(status_.begin(), status_.end(), [](const ProcessStatus& s) {
    return s.state == ProcessState::Stopped || s.state == ProcessState::Exited;
  });
}

std::vector<SupervisorEvent> Supervisor::takeEvents() {
  std::vector<SupervisorEvent> out;
  out.swap(events_);
  return out;
}

void Supervisor::event(TimeMs at, const std::string& process, std::string text) {
  events_.push_back({at, process, std::move(text)});
}

}  // namespace cobot::deploy
