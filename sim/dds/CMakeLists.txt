# cobot-sim's DDS adapter: conversions of the world's structs, the node, the scenario
# executor, the robot processes it may own, and the paced simulation loop.
cobot_library(cobot_sim_dds
  SRCS convert.cc sim_node.cc scenario_executor.cc robot_processes.cc simulation.cc
  DEPS cobot_sim_world cobot_sim_scenario cobot_dds)
