cobot_test(navigation_test
  SRCS main.cc clearance_map_test.cc planner_test.cc path_follower_test.cc obstacle_stop_test.cc
       blockage_test.cc
  DEPS cobot_navigation cobot_common
  TIMEOUT 120)
