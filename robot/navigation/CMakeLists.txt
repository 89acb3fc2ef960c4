# Navigation core: clearance queries, the OMPL global planner, the path follower and the
# obstacle stop. Pure: no DDS; OMPL stays inside planner.cc.
cobot_library(cobot_navigation
  SRCS clearance_map.cc planner.cc path_follower.cc obstacle_stop.cc
  DEPS cobot_common
  PRIVATE_DEPS cobot::ompl)
