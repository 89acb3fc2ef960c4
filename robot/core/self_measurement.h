// What a robot process measures of itself and logs every --stats-every seconds of fleet time:
// its control ticks (and how late they ran) and its scan processing. One line per robot, in
// the process's log, written by format() and read back by parseSelfMeasurement() (the fleet
// benchmark reads the robots' logs):
//
//   self-measurement robot=cobot1 fleet_ms=... ticks=... late_ticks=... tick_late_max_ms=...
//     scans=... late_scans=... dropped_scans=... scan_age_max_ms=... scan_cpu_ms=... scan_cpu_max_ms=...
#pragma once

#include "common/time.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace cobot::robot {

struct SelfMeasurement {
  std::string robot;
  TimeMs fleet_ms = 0;
  std::int64_t ticks = 0;       // control ticks since the start
  std::int64_t late_ticks = 0;  // of them, started a whole period or more after they were due
  TimeMs tick_late_max_ms = 0;  // since the previous line
  std::int64_t scans = 0, late_scans = 0, dropped_scans = 0;  // since the start (ScanStats)
  TimeMs scan_age_max_ms = 0;                                 // since the previous line
  double scan_cpu_ms = 0.0;                                   // since the start
  double scan_cpu_max_ms = 0.0;                               // since the previous line

  std::string format() const;  // the line, from "self-measurement " on
};

// The measurement in a log line (anywhere after its "self-measurement " marker), or nothing
// when the line has none or it is cut off or malformed.
std::optional<SelfMeasurement> parseSelfMeasurement(std::string_view line);

}  // namespace cobot::robot
