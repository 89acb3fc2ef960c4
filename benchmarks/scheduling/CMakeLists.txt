cobot_benchmark(scheduling_benchmark SRCS scheduling_benchmark.cc DEPS cobot_scheduling)

# Plain executables (they print as they go and write SVG figures): quality on the public
# Solomon / Li & Lim instances and small exact comparisons; solve and insertion speed.
cobot_library(cobot_scheduling_bench SRCS instances.cc svg_chart.cc DEPS cobot_scheduling)
target_compile_definitions(cobot_scheduling_bench PRIVATE COBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cobot_executable(scheduling_quality SRCS scheduling_quality.cc DEPS cobot_scheduling_bench)
set_target_properties(scheduling_quality PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
cobot_executable(scheduling_speed SRCS scheduling_speed.cc DEPS cobot_scheduling_bench)
set_target_properties(scheduling_speed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
