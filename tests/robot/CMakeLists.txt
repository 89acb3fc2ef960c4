# The robot: executive unit tests (pure), its navigation in closed loop with the simulated world
# (pure, deterministic), and the DDS integration of a real cobot-robot with a
# real cobot-server and a fake base in the test.
# robot_inputs_test: a process's one reader per input topic hands each of its robots their own
# samples, over real DDS.
cobot_test(executive_test
  SRCS executive_test.cc navigator_test.cc
  DEPS cobot_executive
  TIMEOUT 60)

cobot_test(robot_dds_test
  SRCS robot_dds_test.cc
  DEPS cobot_dds
  LABELS dds
  TIMEOUT 90)
add_dependencies(robot_dds_test cobot-robot cobot-server)

cobot_test(closed_loop_test
  SRCS closed_loop_test.cc
  DEPS cobot_executive cobot_localization cobot_robot_core cobot_sim_world
  TIMEOUT 300)

cobot_test(robot_inputs_test
  SRCS robot_inputs_test.cc
  DEPS cobot_robot_dds
  LABELS dds
  TIMEOUT 60)

# The robot core: RobotController's decisions, the self-measurement line and the robot's
# config file, without DDS.
cobot_test(robot_controller_test
  SRCS robot_controller_test.cc robot_config_file_test.cc
  DEPS cobot_robot_core
  TIMEOUT 60)
