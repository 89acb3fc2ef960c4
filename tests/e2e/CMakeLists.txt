# End-to-end tests: cobot-server + cobot-sim + cobot-robot processes over DDS, on the sim clock.

# Each test binary is its own fleet on its own DDS domain; they need all three executables.
foreach(test task_types preempt carrying passerby restart demonstrations pose lockstep conversation)
  cobot_test(e2e_${test}_test SRCS ${test}_test.cc DEPS cobot_sim_dds cobot_store LABELS e2e TIMEOUT 180)
  add_dependencies(e2e_${test}_test cobot-robot cobot-server cobot-sim)
  # One fleet at a time: each is a handful of processes on the fleet clock, and two at once
  # on two cores starve the robots' control loops while the simulated world runs on.
  set_tests_properties(e2e_${test}_test PROPERTIES RESOURCE_LOCK cobot_fleet)
endforeach()
