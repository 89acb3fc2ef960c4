cobot_test(sim_world_test SRCS world_test.cc DEPS cobot_sim_world)
cobot_test(sim_scenario_test SRCS scenario_test.cc DEPS cobot_sim_scenario)
