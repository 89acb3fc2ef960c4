# Fleet scale (issue 7): robots with localization and navigation at real time, and the
# simulator's speed-up, with the real processes; figures in benchmarks/RESULTS.md.
cobot_benchmark(fleet_scale SRCS fleet_scale.cc DEPS cobot_sim_dds cobot_scheduling_bench cobot_robot_core CLI11::CLI11)
# tests/testing/process.h (child processes that die with the benchmark) names the build's bin folder.
target_compile_definitions(fleet_scale PRIVATE COBOT_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(fleet_scale cobot-server cobot-sim cobot-robot)
