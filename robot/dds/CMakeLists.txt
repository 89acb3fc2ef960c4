# The robot's DDS adapter: one RobotNode per robot (schedule, sensors and dialog in; status,
# events, commands and words out) over the executive, navigation, localization and dialog
# cores, the process's one reader per input topic that hands each robot its samples
# (RobotInputs), and the pose source that picks odometry or the localizer.
cobot_library(cobot_robot_dds
  SRCS pose_source.cc robot_convert.cc robot_inputs.cc robot_node.cc
  DEPS cobot_executive cobot_dialog cobot_localization cobot_dds)
