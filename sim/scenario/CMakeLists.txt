# Scenario files of cobot-sim: parsing, the timeline of actions, and judging expectations.
cobot_library(cobot_sim_scenario
  SRCS scenario.cc timeline.cc
  DEPS cobot_common
  PRIVATE_DEPS yaml-cpp)
