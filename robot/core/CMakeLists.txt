# The robot's core: RobotController (one robot's decisions: inputs in, commands, status, events
# and words out), the pose source that picks odometry or the localizer, the runner that drives
# the robots of a process on a clock, and their self-measurement line. Pure: no DDS.
cobot_library(cobot_robot_core
  SRCS pose_source.cc robot_config_file.cc robot_controller.cc robot_runner.cc self_measurement.cc
  DEPS cobot_executive cobot_dialog cobot_localization)
