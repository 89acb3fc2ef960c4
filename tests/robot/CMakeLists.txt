# The robot: executive unit tests (pure), and the DDS integration of a real cobot-robot with a
# real cobot-server and a fake base in the test.
cobot_test(executive_test
  SRCS executive_test.cc navigator_test.cc
  DEPS cobot_executive
  TIMEOUT 60)

if(TARGET cobot-robot AND TARGET cobot-server)
  cobot_test(robot_dds_test
    SRCS robot_dds_test.cc
    DEPS cobot_dds
    LABELS dds
    TIMEOUT 90)
  add_dependencies(robot_dds_test cobot-robot cobot-server)
endif()
