# cobot-sim: the world (pure core), scenario files, and later the DDS adapter and main.
foreach(part world scenario dds)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

# The simulator process.
if(TARGET cobot_sim_dds)
  cobot_executable(cobot-sim SRCS main.cc DEPS cobot_sim_dds CLI11::CLI11)
endif()
