cobot_test(sim_world_test SRCS world_test.cc DEPS cobot_sim_world)
cobot_test(sim_scenario_test SRCS scenario_test.cc DEPS cobot_sim_scenario)
# Timing lives here, not in the tests: build-NAME/benchmarks/sim_world_benchmark.
cobot_benchmark(sim_world_benchmark SRCS world_benchmark.cc DEPS cobot_sim_world)
cobot_test(sim_lockstep_test SRCS lockstep_test.cc DEPS cobot_sim_world)
