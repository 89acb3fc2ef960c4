# The robot's DDS adapter: one RobotNode per robot (samples in, the RobotController's outputs
# out) and the process's one reader per input topic that hands each robot its samples
# (RobotInputs).
cobot_library(cobot_robot_dds
  SRCS robot_convert.cc robot_inputs.cc robot_node.cc
  DEPS cobot_robot_core cobot_dds)
