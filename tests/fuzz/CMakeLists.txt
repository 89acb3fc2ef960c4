# Fuzz tests: seeded random and mutated samples of every wire type the server and the robots
# read, in-process through their boundary and cores (wire_fuzz_test) and over DDS against a real
# cobot-server and cobot-robot (bus_fuzz_test, with the cobot-dds-fuzz tool); random and mutated configuration, fleet, scenario, map and
# scheduling-problem files through their loaders (loader_fuzz_test).
cobot_library(cobot_fuzz_samples SRCS wire_samples.cc DEPS cobot_dds)
cobot_library(cobot_fuzz_text SRCS text_mutator.cc DEPS yaml-cpp nlohmann_json::nlohmann_json)

cobot_test(wire_fuzz_test
  SRCS wire_fuzz_test.cc
  DEPS cobot_fuzz_samples cobot_booking cobot_store cobot_robot_dds
  LABELS fuzz
  TIMEOUT 300)

cobot_test(loader_fuzz_test
  SRCS loader_fuzz_test.cc
  DEPS cobot_fuzz_text cobot_server_config cobot_launcher cobot_store cobot_sim_scenario cobot_scheduling
  LABELS fuzz
  TIMEOUT 300)

# cobot-dds-fuzz (in bin/ with the fleet's executables) and bus_fuzz_test, which turns it on a
# real server and robot.
cobot_library(cobot_fuzz_bus SRCS bus_topics.cc DEPS cobot_fuzz_samples)
cobot_executable(cobot-dds-fuzz SRCS dds_fuzz_main.cc DEPS cobot_fuzz_bus CLI11::CLI11)

cobot_test(bus_fuzz_test
  SRCS bus_fuzz_test.cc
  DEPS cobot_fuzz_bus
  LABELS fuzz
  TIMEOUT 300)
add_dependencies(bus_fuzz_test cobot-dds-fuzz cobot-server cobot-robot)
