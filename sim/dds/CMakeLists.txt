# cobot-sim's DDS adapter: conversions of the world's structs, the node, and the paced
# simulation loop that steps the world and the scenario over it.
cobot_library(cobot_sim_dds
  SRCS convert.cc sim_node.cc simulation.cc
  DEPS cobot_sim_world cobot_sim_scenario cobot_sim_processes cobot_dds)
