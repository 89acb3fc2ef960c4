#include "common/schedule_svg.h"

#include "tests/testing/text.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace cobot {
namespace {

Task planned(TaskId id, TaskType type, std::string destination, TimeMs start, TimeMs end) {
  Task t;
  t.id = id;
  t.type = type;
  t.destination = std::move(destination);
  t.window_start = start - kMinuteMs;
  t.window_end = end + 10 * kMinuteMs;
  t.planned_start = start;
  t.planned_end = end;
  return t;
}

constexpr TimeMs kNow = 1'767'603'600'000;  // 2026-01-05T09:00:00Z

TEST(ScheduleSvg, OneRowPerRobotOneBarAndWindowPerTask) {
  const std::vector<RobotSchedule> schedules{
      {"cobot1",
       3,
       kNow,
       {planned(1, TaskType::GoToLocation, "7405", kNow + kMinuteMs, kNow + 3 * kMinuteMs),
        planned(4, TaskType::DeliverObject, "R&D <lab>", kNow + 4 * kMinuteMs, kNow + 9 * kMinuteMs)}},
      {"cobot2", 1, kNow, {planned(2, TaskType::Telepresence, "7412", kNow, kNow + 20 * kMinuteMs)}},
      {"cobot3", 1, kNow, {}},
  };
  const std::string svg = renderScheduleSvg(schedules, {.title = "fleet", .now = kNow});
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  for (const char* robot : {"cobot1 (2)", "cobot2 (1)", "cobot3 (0)"})
    EXPECT_NE(svg.find(robot), std::string::npos) << robot;
  // Three tasks: a window band and a planned bar each (plus the legend's five swatches).
  EXPECT_EQ(testing::occurrences(svg, "fill-opacity=\"0.12\""), 3u);
  EXPECT_EQ(testing::occurrences(svg, "<title>"), 3u);
  EXPECT_NE(svg.find("#4 R&amp;D &lt;lab&gt;"), std::string::npos) << "labels are escaped";
  EXPECT_EQ(svg.find("R&D <lab>"), std::string::npos);
  EXPECT_NE(svg.find("+10m"), std::string::npos) << "axis relative to now";
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos) << "a line at now";
}

TEST(ScheduleSvg, LaterTasksLieFurtherRight) {
  const std::vector<RobotSchedule> schedules{
      {"cobot1",
       1,
       kNow,
       {planned(1, TaskType::GoToLocation, "a", kNow, kNow + kMinuteMs),
        planned(2, TaskType::GoToLocation, "b", kNow + 30 * kMinuteMs, kNow + 31 * kMinuteMs)}}};
  const std::string svg = renderScheduleSvg(schedules);
  const auto xOfLabel = [&](const std::string& label) {
    const auto at = svg.rfind("x=\"", svg.find(">" + label + "</text>"));
    return std::stod(svg.substr(at + 3));
  };
  EXPECT_LT(xOfLabel("#1 a") + 100, xOfLabel("#2 b"));
  EXPECT_NE(svg.find("09:"), std::string::npos) << "clock time on the axis without now";
}

TEST(ScheduleSvg, NoTasksIsSaidAndAnUnwritablePathIsAnError) {
  EXPECT_NE(renderScheduleSvg({}).find("no scheduled tasks"), std::string::npos);
  EXPECT_THROW(writeScheduleSvg("/nonexistent-dir/schedule.svg", {}), std::runtime_error);
  const auto file = std::filesystem::temp_directory_path() / "cobot-schedule-svg-test.svg";
  writeScheduleSvg(file, {{"cobot1", 1, kNow, {}}});
  EXPECT_GT(std::filesystem::file_size(file), 100u);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace cobot
