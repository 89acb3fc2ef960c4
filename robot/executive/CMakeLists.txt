# The robot's executive: tasks -> the paper's actions, schedule following with preemption and
# resumption, and the navigator that carries out its navigations (planner, follower, obstacle
# stop). Pure: no DDS, time passed in.
cobot_library(cobot_executive
  SRCS actions.cc executive.cc navigator.cc
  DEPS cobot_common cobot_navigation)
