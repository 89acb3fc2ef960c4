# Localization: unit tests on small synthetic worlds, and the simulated laser they share with
# the localization benchmarks.
cobot_library(cobot_localization_testkit
  SRCS testkit/sim_laser.cc
  DEPS cobot_localization cobot_common)

cobot_test(localization_test
  SRCS localization_test.cc
  DEPS cobot_localization cobot_localization_testkit
  LABELS unit)
