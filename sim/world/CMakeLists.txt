# The pure, deterministic, steppable world of cobot-sim (no DDS here: sim/dds adapts it).
cobot_library(cobot_sim_world
  SRCS laser.cc base.cc odometry.cc world.cc picture.cc lockstep.cc
  DEPS cobot_common)
