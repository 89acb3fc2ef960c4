# Planner quality and speed against the visibility-graph optimum (common/travel_oracle).
cobot_benchmark(navigation_benchmark SRCS navigation_benchmark.cc DEPS cobot_navigation cobot_common)
