cobot_test(sim_world_test SRCS world_test.cc DEPS cobot_sim_world)
