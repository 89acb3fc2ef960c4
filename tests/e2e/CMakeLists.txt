# End-to-end tests: cobot-server + cobot-sim + cobot-robot processes over DDS, on the sim clock.

# tests/CMakeLists.txt does not list tests/simproc (cobot-sim's own tests): bring it in here
# unless it was added there.
if(NOT TARGET simproc_convert_test)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../simproc ${CMAKE_CURRENT_BINARY_DIR}/../simproc)
endif()

# Each test binary is its own fleet on its own DDS domain; they need all three executables.
if(TARGET cobot-robot AND TARGET cobot-server AND TARGET cobot-sim)
  foreach(test task_types preempt carrying passerby restart demonstrations pose)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${test}_test.cc)
      cobot_test(e2e_${test}_test SRCS ${test}_test.cc DEPS cobot_sim_dds cobot_store LABELS e2e TIMEOUT 180)
      add_dependencies(e2e_${test}_test cobot-robot cobot-server cobot-sim)
      # One fleet at a time: each is a handful of processes on the fleet clock, and two at once
      # on two cores starve the robots' control loops while the simulated world runs on.
      set_tests_properties(e2e_${test}_test PROPERTIES RESOURCE_LOCK cobot_fleet)
    endif()
  endforeach()
endif()
