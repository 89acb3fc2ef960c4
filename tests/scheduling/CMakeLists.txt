cobot_test(scheduling_core_test SRCS scheduling_core_test.cc DEPS cobot_scheduling nlohmann_json::nlohmann_json TIMEOUT 120)
cobot_test(scheduling_exact_test SRCS scheduling_exact_test.cc DEPS cobot_scheduling TIMEOUT 120)
cobot_test(scheduling_loads_test SRCS scheduling_loads_test.cc DEPS cobot_scheduling nlohmann_json::nlohmann_json TIMEOUT 120)
cobot_test(scheduling_route_test SRCS scheduling_route_test.cc DEPS cobot_scheduling TIMEOUT 120)
