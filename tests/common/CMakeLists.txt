cobot_test(common_test
  SRCS time_test.cc task_test.cc config_test.cc geometry_test.cc utf8_test.cc text_test.cc clock_guard_test.cc
  DEPS cobot_common nlohmann_json::nlohmann_json)
cobot_test(wall_grid_test SRCS wall_grid_test.cc DEPS cobot_common)
