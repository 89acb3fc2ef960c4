#include "common/schedule_svg.h"

#include "common/svg.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace cobot {
namespace {

constexpr double kLabelColumn = 110.0;  // px for the robot ids
constexpr double kRowHeight = 44.0;
constexpr double kBarHeight = 18.0;
constexpr double kTop = 56.0;  // title and legend
constexpr double kAxisSpace = 34.0;
constexpr double kMargin = 12.0;

std::string colourOf(TaskType type) {
  switch (type) {
    case TaskType::GoToLocation: return "#1f77b4";
    case TaskType::DeliverObject: return "#d62728";
    case TaskType::DeliverMessage: return "#2ca02c";
    case TaskType::Telepresence: return "#9467bd";
    case TaskType::MultiObjectDeliver: return "#ff7f0e";
  }
  return "#7f7f7f";
}

std::string labelOf(const Task& t) {
  std::string where = t.destination;
  if (t.type == TaskType::MultiObjectDeliver && !t.stops.empty()) where = t.stops.back().place;
  return "#" + std::to_string(t.id) + (where.empty() ? "" : " " + where);
}

// A tick step in minutes that gives at most about 12 ticks over `span_ms`.
TimeMs tickStep(TimeMs span_ms) {
  for (TimeMs minutes : {1, 2, 5, 10, 15, 30, 60, 120, 240, 480, 720, 1440})
    if (span_ms / (minutes * kMinuteMs) <= 12) return minutes * kMinuteMs;
  return 2880 * kMinuteMs;
}

// The time range drawn: every planned interval and `now`, padded; windows are clipped to it
// (a day-long window would otherwise squash every bar to a sliver).
std::pair<TimeMs, TimeMs> rangeOf(const std::vector<RobotSchedule>& schedules, const std::optional<TimeMs>& now) {
  TimeMs lo = now.value_or(std::numeric_limits<TimeMs>::max()), hi = now.value_or(std::numeric_limits<TimeMs>::min());
  for (const auto& s : schedules)
    for (const auto& t : s.tasks) {
      lo = std::min({lo, t.planned_start, t.planned_end});
      hi = std::max({hi, t.planned_start, t.planned_end});
    }
  if (lo > hi) lo = hi = 0;
  const TimeMs span = std::max<TimeMs>(hi - lo, 5 * kMinuteMs);
  return {lo - span / 20, lo + span + span / 20};
}

}  // namespace

std::string renderScheduleSvg(const std::vector<RobotSchedule>& schedules, const ScheduleChart& chart) {
  const auto [t0, t1] = rangeOf(schedules, chart.now);
  const double axis = std::max(chart.width, 200.0);
  const double rows = static_cast<double>(std::max<std::size_t>(schedules.size(), 1));
  const double width = kMargin + kLabelColumn + axis + kMargin;
  const double height = kTop + rows * kRowHeight + kAxisSpace + kMargin;
  const auto x = [&, t0 = t0, t1 = t1](TimeMs t) {
    const TimeMs clipped = std::clamp(t, t0, t1);
    return kMargin + kLabelColumn + axis * static_cast<double>(clipped - t0) / static_cast<double>(t1 - t0);
  };
  const double bottom = kTop + rows * kRowHeight;

  std::ostringstream o;
  o.precision(1);
  o << std::fixed;
  o << svgStart(width, height, "font-size=\"12\"");
  if (!chart.title.empty())
    o << "<text x=\"" << kMargin << "\" y=\"20\" font-size=\"15\">" << svgEscape(chart.title) << "</text>\n";
  double legend = kMargin;
  for (TaskType type : kAllTaskTypes) {
    o << "<rect x=\"" << legend << "\" y=\"32\" width=\"12\" height=\"12\" fill=\"" << colourOf(type) << "\"/>"
      << "<text x=\"" << legend + 16 << "\" y=\"43\">" << toString(type) << "</text>\n";
    legend += 30 + 7.0 * static_cast<double>(toString(type).size());
  }
  o << "<text x=\"" << legend + 10 << "\" y=\"43\" fill=\"#666\">pale: time window; bar: planned</text>\n";

  // Time axis: grid lines and labels, relative to now when given, else clock time (UTC).
  const TimeMs step = tickStep(t1 - t0);
  const TimeMs origin = chart.now.value_or(0);
  for (TimeMs t = origin + ((t0 - origin) / step) * step; t <= t1; t += step) {
    if (t < t0) continue;
    const double px = x(t);
    std::string label;
    if (chart.now) {
      const TimeMs minutes = (t - origin) / kMinuteMs;
      label = (minutes > 0 ? "+" : "") + std::to_string(minutes) + "m";
    } else {
      label = formatIso8601(t).substr(11, 5);
    }
    o << "<line x1=\"" << px << "\" y1=\"" << kTop << "\" x2=\"" << px << "\" y2=\"" << bottom
      << "\" stroke=\"#ddd\"/><text x=\"" << px << "\" y=\"" << bottom + 16
      << "\" text-anchor=\"middle\" fill=\"#444\">" << label << "</text>\n";
  }
  o << "<text x=\"" << kMargin + kLabelColumn + axis << "\" y=\"" << bottom + 30
    << "\" text-anchor=\"end\" fill=\"#444\">" << (chart.now ? "minutes from now" : "time (UTC)") << "</text>\n";

  if (schedules.empty() ||
      std::all_of(schedules.begin(), schedules.end(), [](const RobotSchedule& s) { return s.tasks.empty(); }))
    o << "<text x=\"" << kMargin + kLabelColumn + 10 << "\" y=\"" << kTop + 26
      << "\" fill=\"#666\">no scheduled tasks</text>\n";

  for (std::size_t r = 0; r < schedules.size(); ++r) {
    const RobotSchedule& s = schedules[r];
    const double row = kTop + static_cast<double>(r) * kRowHeight;
    const double bar = row + (kRowHeight - kBarHeight) / 2;
    o << "<line x1=\"" << kMargin << "\" y1=\"" << row + kRowHeight << "\" x2=\"" << width - kMargin << "\" y2=\""
      << row + kRowHeight << "\" stroke=\"#eee\"/>\n";
    o << "<text x=\"" << kMargin << "\" y=\"" << row + kRowHeight / 2 + 4 << "\">" << svgEscape(s.robot) << " ("
      << s.tasks.size() << ")</text>\n";
    for (const auto& t : s.tasks) {
      const std::string colour = colourOf(t.type);
      o << "<rect x=\"" << x(t.window_start) << "\" y=\"" << row + 4 << "\" width=\""
        << std::max(0.0, x(t.window_end) - x(t.window_start)) << "\" height=\"" << kRowHeight - 8 << "\" fill=\""
        << colour << "\" fill-opacity=\"0.12\"/>\n";
      o << "<rect x=\"" << x(t.planned_start) << "\" y=\"" << bar << "\" width=\""
        << std::max(2.0, x(t.planned_end) - x(t.planned_start)) << "\" height=\"" << kBarHeight << "\" fill=\""
        << colour << "\"><title>"
        << svgEscape(labelOf(t) + " (" + std::string(toString(t.type)) + "), planned " +
                     formatIso8601(t.planned_start) + " .. " + formatIso8601(t.planned_end))
        << "</title></rect>\n";
      o << "<text x=\"" << x(t.planned_start) + 2 << "\" y=\"" << bar - 3 << "\" font-size=\"10\">"
        << svgEscape(labelOf(t)) << "</text>\n";
    }
  }
  if (chart.now)
    o << "<line x1=\"" << x(*chart.now) << "\" y1=\"" << kTop - 4 << "\" x2=\"" << x(*chart.now) << "\" y2=\"" << bottom
      << "\" stroke=\"#000\" stroke-dasharray=\"4 3\"/>\n";
  o << "</svg>\n";
  return o.str();
}

void writeScheduleSvg(const std::filesystem::path& path, const std::vector<RobotSchedule>& schedules,
                      const ScheduleChart& chart) {
  writeSvgFile(path, renderScheduleSvg(schedules, chart));
}

}  // namespace cobot
