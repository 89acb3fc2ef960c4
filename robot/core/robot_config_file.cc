#include "robot/core/robot_config_file.h"

#include <stdexcept>

namespace cobot::robot {

namespace {

// Runs a validator that throws std::invalid_argument, as a ConfigError at `section`.
template <typename Validate>
void check(const ConfigNode& section, Validate&& validate) {
  try {
    validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(section.where() + ": " + e.what());
  }
}

void readExecutive(const ConfigNode& n, executive::ExecutiveOptions& o) {
  o.ask_timeout = n.get<TimeMs>("ask_timeout_ms", o.ask_timeout);
  if (n.has("on_ask_timeout")) {
    const auto text = n.get<std::string>("on_ask_timeout", "");
    if (text != "continue" && text != "fail")
      throw ConfigError(n.where("on_ask_timeout") + ": on_ask_timeout is 'continue' or 'fail', not '" + text + "'");
    o.on_ask_timeout = text == "fail" ? executive::AskTimeout::Fail : executive::AskTimeout::Continue;
  }
  o.speak_duration = n.get<TimeMs>("speak_duration_ms", o.speak_duration);
  check(n, [&] { o.validate(); });
}

void readNavigation(const ConfigNode& n, executive::NavigatorOptions& o) {
  auto& f = o.follower;
  f.max_speed = n.get("max_speed", f.max_speed);
  f.max_accel = n.get("max_accel", f.max_accel);
  f.max_omega = n.get("max_omega", f.max_omega);
  f.max_alpha = n.get("max_alpha", f.max_alpha);
  f.lookahead = n.get("lookahead", f.lookahead);
  f.goal_tolerance = n.get("goal_tolerance", f.goal_tolerance);
  f.heading_tolerance = n.get("heading_tolerance", f.heading_tolerance);
  auto& s = o.stop;
  s.robot_radius = n.get("robot_radius", s.robot_radius);
  s.side_margin = n.get("side_margin", s.side_margin);
  s.min_stop_distance = n.get("min_stop_distance", s.min_stop_distance);
  s.max_decel = n.get("max_decel", s.max_decel);
  s.resume_distance = n.get("resume_distance", s.resume_distance);
  s.replan_after = n.get<TimeMs>("replan_blocked_after_ms", s.replan_after);
  o.stall_after = n.get<TimeMs>("stall_after_ms", o.stall_after);
  o.max_stall_replans = n.get("max_stall_replans", o.max_stall_replans);
  o.give_up_blocked_after = n.get<TimeMs>("give_up_blocked_after_ms", o.give_up_blocked_after);
  check(n, [&] {
    f.validate();
    s.validate();
    o.validate();
  });
}

void readLocalization(const ConfigNode& n, localization::LocalizerOptions& o) {
  o.max_points = n.get("max_points", o.max_points);
  o.node_distance = n.get("node_distance", o.node_distance);
  o.node_angle = n.get("node_angle", o.node_angle);
  o.window_size = n.get("window_size", o.window_size);
  o.initial_xy = n.get("initial_xy", o.initial_xy);
  o.initial_theta = n.get("initial_theta", o.initial_theta);
  o.odom_xy_min = n.get("odom_xy_min", o.odom_xy_min);
  o.odom_xy_per_m = n.get("odom_xy_per_m", o.odom_xy_per_m);
  o.odom_theta_min = n.get("odom_theta_min", o.odom_theta_min);
  o.odom_theta_per_rad = n.get("odom_theta_per_rad", o.odom_theta_per_rad);
  o.odom_theta_per_m = n.get("odom_theta_per_m", o.odom_theta_per_m);
  o.lost_after = n.get<TimeMs>("lost_after_ms", o.lost_after);
  if (auto why = o.validate()) throw ConfigError(n.where() + ": " + *why);
}

void readDialog(const ConfigNode& n, RobotConfig& c) {
  auto& d = c.dialog;
  d.listen_timeout = n.get<TimeMs>("listen_timeout_ms", d.listen_timeout);
  d.confirm_timeout = n.get<TimeMs>("confirm_timeout_ms", d.confirm_timeout);
  d.choose_timeout = n.get<TimeMs>("choose_timeout_ms", d.choose_timeout);
  d.ask_timeout = n.get<TimeMs>("ask_timeout_ms", d.ask_timeout);
  d.anything_else_timeout = n.get<TimeMs>("anything_else_timeout_ms", d.anything_else_timeout);
  d.max_dialog = n.get<TimeMs>("max_dialog_ms", d.max_dialog);
  d.session_gap = n.get<TimeMs>("session_gap_ms", d.session_gap);
  d.rest_after_cap = n.get<TimeMs>("rest_after_cap_ms", d.rest_after_cap);
  d.reprompts = n.get("reprompts", d.reprompts);
  d.max_misunderstood = n.get("max_misunderstood", d.max_misunderstood);
  d.model_threshold = n.get("model_threshold", d.model_threshold);
  d.clarify_below = n.get("clarify_below", d.clarify_below);
  d.model_floor = n.get("model_floor", d.model_floor);
  c.speak.per_speaker = n.get<TimeMs>("speak_per_speaker_ms", c.speak.per_speaker);
  c.speak.overall = n.get<TimeMs>("speak_overall_ms", c.speak.overall);
  c.handler.window = n.atLeast<TimeMs>("task_window_ms", c.handler.window, 1);
  check(n, [&] {
    d.validate();
    c.speak.validate();
  });
}

}  // namespace

RobotConfig applyRobotConfig(const ConfigNode& root, RobotConfig config) {
  const ConfigNode r = root.child("robot");
  if (r.has("pose_source")) {
    const auto text = r.get<std::string>("pose_source", "");
    const auto kind = parsePoseSourceKind(text);
    if (!kind)
      throw ConfigError(r.where("pose_source") + ": pose_source is 'odometry' or 'localization', not '" + text + "'");
    config.pose_source = *kind;
  }
  config.status_period = r.atLeast<TimeMs>("status_period_ms", config.status_period, 1);
  config.command_period = r.atLeast<TimeMs>("command_period_ms", config.command_period, 0);
  config.scan_late_after = r.atLeast<TimeMs>("scan_late_after_ms", config.scan_late_after, 1);
  config.server_timeout =
      std::chrono::milliseconds(r.atLeast<long>("server_timeout_ms", config.server_timeout.count(), 1));
  readExecutive(r.child("executive"), config.executive);
  readNavigation(r.child("navigation"), config.navigator);
  readLocalization(r.child("localization"), config.localizer);
  readDialog(r.child("dialog"), config);
  root.finish();
  return config;
}

RobotConfig loadRobotConfig(const std::filesystem::path& file, RobotConfig defaults) {
  return applyRobotConfig(ConfigNode::load(file), std::move(defaults));
}

}  // namespace cobot::robot
