// Pictures of the robots' schedules as SVG, a Gantt chart: one row per robot; each task's time
// window as a pale band and its planned interval as a bar coloured by task type, labelled with
// its id and destination; a time axis in minutes and a line at "now". `cobotctl schedule --svg`
// and the main job draw the fleet's live schedules with it.
#pragma once

#include "common/fleet.h"
#include "common/time.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cobot {

struct ScheduleChart {
  std::string title;          // drawn above the chart when not empty
  std::optional<TimeMs> now;  // a vertical line, and the axis's origin when given
  double width = 1000.0;      // pixels of the time axis
};

// A complete SVG document of `schedules` (their robots in the given order).
std::string renderScheduleSvg(const std::vector<RobotSchedule>& schedules, const ScheduleChart& chart = {});
// Writes renderScheduleSvg() to `path`; throws std::runtime_error when it cannot be written.
void writeScheduleSvg(const std::filesystem::path& path, const std::vector<RobotSchedule>& schedules,
                      const ScheduleChart& chart = {});

}  // namespace cobot
