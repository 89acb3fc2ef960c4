# Localization benchmarks: simulated runs on the synthetic office floor and GHC4 (accuracy,
# time per scan, divergence, kidnap recovery) and scan-to-scan matching on the MIT CSAIL log.
cobot_library(cobot_localization_bench
  SRCS sim_run.cc svg_plot.cc
  DEPS cobot_localization cobot_sim_world cobot_common)

cobot_benchmark(localization_sim_bench
  SRCS localization_sim_bench.cc
  DEPS cobot_localization_bench cobot_localization_testkit CLI11::CLI11)

cobot_benchmark(localization_mit_bench
  SRCS localization_mit_bench.cc
  DEPS cobot_localization_bench CLI11::CLI11)
