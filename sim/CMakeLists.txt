# cobot-sim: the world (pure core), scenario files and their executor, the robot processes it
# may own, the DDS adapter and main.
foreach(part world scenario processes dds)
  add_subdirectory(${part})
endforeach()

cobot_executable(cobot-sim SRCS main.cc DEPS cobot_sim_dds CLI11::CLI11)
