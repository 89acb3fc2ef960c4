// cobot-robot --config: the example file is every default, a file changes only what it says,
// and a typo or a value that cannot work is refused naming the file, the line and the key.
#include "robot/core/robot_config_file.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace cobot::robot {
namespace {

RobotConfig cobotRobotDefaults() {
  RobotConfig c;
  c.pose_source = PoseSourceKind::Localization;
  return c;
}

std::string errorOf(const std::string& yaml) {
  try {
    applyRobotConfig(ConfigNode::parse(yaml, "robot.yaml"), {});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotConfigFile, TheExampleFileHoldsEveryDefault) {
  const RobotConfig d = cobotRobotDefaults();
  const RobotConfig c =
      loadRobotConfig(std::filesystem::path(COBOT_SOURCE_DIR) / "deploy" / "robot.yaml", RobotConfig{});
  EXPECT_EQ(c.pose_source, d.pose_source);
  EXPECT_EQ(c.status_period, d.status_period);
  EXPECT_EQ(c.command_period, d.command_period);
  EXPECT_EQ(c.scan_late_after, d.scan_late_after);
  EXPECT_EQ(c.server_timeout, d.server_timeout);
  EXPECT_EQ(c.executive.ask_timeout, d.executive.ask_timeout);
  EXPECT_EQ(c.executive.on_ask_timeout, d.executive.on_ask_timeout);
  EXPECT_EQ(c.executive.speak_duration, d.executive.speak_duration);
  EXPECT_EQ(c.navigator.follower.max_speed, d.navigator.follower.max_speed);
  EXPECT_EQ(c.navigator.follower.max_alpha, d.navigator.follower.max_alpha);
  EXPECT_EQ(c.navigator.follower.heading_tolerance, d.navigator.follower.heading_tolerance);
  EXPECT_EQ(c.navigator.stop.robot_radius, d.navigator.stop.robot_radius);
  EXPECT_EQ(c.navigator.stop.resume_distance, d.navigator.stop.resume_distance);
  EXPECT_EQ(c.navigator.stop.replan_after, d.navigator.stop.replan_after);
  EXPECT_EQ(c.navigator.stall_after, d.navigator.stall_after);
  EXPECT_EQ(c.navigator.max_stall_replans, d.navigator.max_stall_replans);
  EXPECT_EQ(c.navigator.give_up_blocked_after, d.navigator.give_up_blocked_after);
  EXPECT_EQ(c.localizer.max_points, d.localizer.max_points);
  EXPECT_EQ(c.localizer.node_angle, d.localizer.node_angle);
  EXPECT_EQ(c.localizer.window_size, d.localizer.window_size);
  EXPECT_EQ(c.localizer.odom_xy_per_m, d.localizer.odom_xy_per_m);
  EXPECT_EQ(c.localizer.odom_theta_per_m, d.localizer.odom_theta_per_m);
  EXPECT_EQ(c.localizer.lost_after, d.localizer.lost_after);
  EXPECT_EQ(c.dialog.listen_timeout, d.dialog.listen_timeout);
  EXPECT_EQ(c.dialog.anything_else_timeout, d.dialog.anything_else_timeout);
  EXPECT_EQ(c.dialog.max_dialog, d.dialog.max_dialog);
  EXPECT_EQ(c.dialog.rest_after_cap, d.dialog.rest_after_cap);
  EXPECT_EQ(c.dialog.max_misunderstood, d.dialog.max_misunderstood);
  EXPECT_EQ(c.dialog.model_threshold, d.dialog.model_threshold);
  EXPECT_EQ(c.dialog.clarify_below, d.dialog.clarify_below);
  EXPECT_EQ(c.dialog.model_floor, d.dialog.model_floor);
  EXPECT_EQ(c.speak.per_speaker, d.speak.per_speaker);
  EXPECT_EQ(c.speak.overall, d.speak.overall);
  EXPECT_EQ(c.handler.window, d.handler.window);
}

TEST(RobotConfigFile, AFileChangesOnlyWhatItSaysAndKeepsTheIdAndStart) {
  RobotConfig base;
  base.id = "cobot7";
  base.start = {1, 2, 3};
  const RobotConfig c = applyRobotConfig(ConfigNode::parse(R"(
robot:
  pose_source: odometry
  navigation: {max_speed: 0.4}
  dialog: {speak_per_speaker_ms: 10000, task_window_ms: 600000}
  executive: {on_ask_timeout: fail}
)"),
                                         base);
  EXPECT_EQ(c.id, "cobot7");
  EXPECT_EQ(c.start.y, 2);
  EXPECT_EQ(c.pose_source, PoseSourceKind::Odometry);
  EXPECT_EQ(c.navigator.follower.max_speed, 0.4);
  EXPECT_EQ(c.navigator.follower.max_accel, base.navigator.follower.max_accel);
  EXPECT_EQ(c.speak.per_speaker, 10000);
  EXPECT_EQ(c.handler.window, 600'000);
  EXPECT_EQ(c.executive.on_ask_timeout, executive::AskTimeout::Fail);
  EXPECT_EQ(c.localizer.window_size, base.localizer.window_size);
}

TEST(RobotConfigFile, TyposAndValuesThatCannotWorkAreRefusedByName) {
  auto e = errorOf("robot:\n  navigation:\n    max_sped: 0.4\n");
  EXPECT_NE(e.find("max_sped"), std::string::npos) << e;
  EXPECT_NE(e.find("robot.yaml:3"), std::string::npos) << e;
  e = errorOf("robots: {}\n");
  EXPECT_NE(e.find("robots"), std::string::npos) << e;
  e = errorOf("robot:\n  navigation:\n    max_speed: -1\n");
  EXPECT_NE(e.find("max_speed"), std::string::npos) << e;
  e = errorOf("robot:\n  pose_source: gps\n");
  EXPECT_NE(e.find("'gps'"), std::string::npos) << e;
  e = errorOf("robot:\n  executive: {on_ask_timeout: maybe}\n");
  EXPECT_NE(e.find("on_ask_timeout"), std::string::npos) << e;
  e = errorOf("robot:\n  status_period_ms: 0\n");
  EXPECT_NE(e.find("status_period_ms"), std::string::npos) << e;
  e = errorOf("robot:\n  localization: {window_size: 0}\n");
  EXPECT_NE(e.find("window_size"), std::string::npos) << e;
  e = errorOf("robot:\n  dialog: {listen_timeout_ms: many}\n");
  EXPECT_NE(e.find("listen_timeout_ms"), std::string::npos) << e;
  e = errorOf("robot:\n  dialog: {model_threshold: 1.5}\n");
  EXPECT_NE(e.find("model_threshold"), std::string::npos) << e;
  e = errorOf("robot:\n  dialog: {task_window_ms: 0}\n");
  EXPECT_NE(e.find("task_window_ms"), std::string::npos) << e;
}

}  // namespace
}  // namespace cobot::robot
