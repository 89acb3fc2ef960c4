#include "robot/core/self_measurement.h"

#include <charconv>
#include <cstdio>
#include <map>
#include <sstream>

namespace cobot::robot {

namespace {

constexpr std::string_view kMarker = "self-measurement ";

template <typename T>
bool number(const std::map<std::string, std::string, std::less<>>& kv, std::string_view key, T& out) {
  const auto it = kv.find(key);
  if (it == kv.end()) return false;
  const char* end = it->second.data() + it->second.size();
  const auto [at, error] = std::from_chars(it->second.data(), end, out);
  return error == std::errc() && at == end;
}

}  // namespace

std::string SelfMeasurement::format() const {
  char cpu[64];
  std::snprintf(cpu, sizeof cpu, "scan_cpu_ms=%.1f scan_cpu_max_ms=%.2f", scan_cpu_ms, scan_cpu_max_ms);
  std::ostringstream out;
  out << kMarker << "robot=" << robot << " fleet_ms=" << fleet_ms << " ticks=" << ticks << " late_ticks=" << late_ticks
      << " tick_late_max_ms=" << tick_late_max_ms << " scans=" << scans << " late_scans=" << late_scans
      << " dropped_scans=" << dropped_scans << " scan_age_max_ms=" << scan_age_max_ms << " " << cpu;
  return out.str();
}

std::optional<SelfMeasurement> parseSelfMeasurement(std::string_view line) {
  const auto at = line.find(kMarker);
  if (at == std::string_view::npos) return std::nullopt;
  std::istringstream words{std::string(line.substr(at + kMarker.size()))};
  std::map<std::string, std::string, std::less<>> kv;
  for (std::string w; words >> w;)
    if (auto eq = w.find('='); eq != std::string::npos) kv[w.substr(0, eq)] = w.substr(eq + 1);
  SelfMeasurement m;
  const auto robot = kv.find("robot");
  if (robot == kv.end() || robot->second.empty()) return std::nullopt;
  m.robot = robot->second;
  const bool ok = number(kv, "fleet_ms", m.fleet_ms) && number(kv, "ticks", m.ticks) &&
                  number(kv, "late_ticks", m.late_ticks) && number(kv, "tick_late_max_ms", m.tick_late_max_ms) &&
                  number(kv, "scans", m.scans) && number(kv, "late_scans", m.late_scans) &&
                  number(kv, "dropped_scans", m.dropped_scans) && number(kv, "scan_age_max_ms", m.scan_age_max_ms) &&
                  number(kv, "scan_cpu_ms", m.scan_cpu_ms) && number(kv, "scan_cpu_max_ms", m.scan_cpu_max_ms);
  if (!ok) return std::nullopt;
  return m;
}

}  // namespace cobot::robot
