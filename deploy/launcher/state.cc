#include "deploy/launcher/state.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>

namespace cobot::deploy {

namespace {

using nlohmann::json;

bool hasUptime(const std::string& state) { return state == "starting" || state == "running" || state == "stopping"; }

}  // namespace

std::vector<LauncherState::Process> snapshot(const std::vector<ProcessStatus>& status, TimeMs steady_now,
                                             TimeMs wall_now) {
  std::vector<LauncherState::Process> out;
  for (const auto& s : status) {
    out.push_back({.name = s.name,
                   .pid = s.pid,
                   .state = toString(s.state),
                   .restarts = s.restarts,
                   .started_at = hasUptime(toString(s.state)) ? wall_now - (steady_now - s.started_at) : 0,
                   .last_exit = s.last_exit ? describe(*s.last_exit) : ""});
  }
  return out;
}

std::string toJson(const LauncherState& state) {
  json processes = json::array();
  for (const auto& p : state.processes)
    processes.push_back({{"name", p.name},
                         {"pid", p.pid},
                         {"state", p.state},
                         {"restarts", p.restarts},
                         {"started_at_ms", p.started_at},
                         {"last_exit", p.last_exit}});
  return json{{"launcher_pid", state.launcher_pid},
              {"fleet", state.fleet},
              {"name", state.name},
              {"domain", state.domain},
              {"profile", state.profile},
              {"updated_at_ms", state.updated_at},
              {"processes", processes}}
      .dump(2);
}

std::optional<LauncherState> parseState(const std::string& text) {
  try {
    const json j = json::parse(text);
    LauncherState state;
    state.launcher_pid = j.at("launcher_pid").get<int>();
    state.fleet = j.at("fleet").get<std::string>();
    state.name = j.at("name").get<std::string>();
    state.domain = j.at("domain").get<int>();
    state.profile = j.at("profile").get<std::string>();
    state.updated_at = j.at("updated_at_ms").get<TimeMs>();
    for (const auto& p : j.at("processes"))
      state.processes.push_back({.name = p.at("name").get<std::string>(),
                                 .pid = p.at("pid").get<int>(),
                                 .state = p.at("state").get<std::string>(),
                                 .restarts = p.at("restarts").get<int>(),
                                 .started_at = p.at("started_at_ms").get<TimeMs>(),
                                 .last_exit = p.at("last_exit").get<std::string>()});
    return state;
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

std::string formatUptime(TimeMs ms) {
  const long s = static_cast<long>(std::max<TimeMs>(ms, 0) / 1000);
  char text[32];
  if (s < 60)
    std::snprintf(text, sizeof text, "%lds", s);
  else if (s < 3600)
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  return text;
}

std::string formatStatus(const LauncherState& state, TimeMs wall_now, bool launcher_alive) {
  std::string out = "fleet '" + state.name + "' (" + state.fleet + ") on DDS domain " + std::to_string(state.domain) +
                    ", profile " + state.profile + ": launcher pid " + std::to_string(state.launcher_pid) +
                    (launcher_alive ? "" : " (not running; last state shown)") + "\n";
  std::size_t width = 7;
  for (const auto& p : state.processes) width = std::max(width, p.name.size());
  char line[512];
  std::snprintf(line, sizeof line, "%-*s  %7s  %-8s  %8s  %8s  %s\n", static_cast<int>(width), "PROCESS", "PID",
                "STATE", "RESTARTS", "UPTIME", "LAST EXIT");
  out += line;
  for (const auto& p : state.processes) {
    const bool up = launcher_alive && hasUptime(p.state);
    const std::string pid = p.pid ? std::to_string(p.pid) : "-";
    const std::string uptime = up ? formatUptime(wall_now - p.started_at) : "-";
    std::snprintf(line, sizeof line, "%-*s  %7s  %-8s  %8d  %8s  %s\n", static_cast<int>(width), p.name.c_str(),
                  pid.c_str(), p.state.c_str(), p.restarts, uptime.c_str(),
                  p.last_exit.empty() ? "-" : p.last_exit.c_str());
    out += line;
  }
  return out;
}

}  // namespace cobot::deploy
