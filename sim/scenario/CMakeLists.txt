# Scenario files of cobot-sim: parsing, the timeline of actions, and their executor in a running
# simulation (actions through a FleetPort, expectations judged). Pure: no DDS.
cobot_library(cobot_sim_scenario
  SRCS scenario.cc timeline.cc executor.cc
  DEPS cobot_common cobot_sim_world
  PRIVATE_DEPS yaml-cpp)
