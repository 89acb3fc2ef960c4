# The robot processes cobot-sim owns with --spawn-robots (POSIX child processes). No DDS.
cobot_library(cobot_sim_processes SRCS robot_processes.cc DEPS cobot_common)
