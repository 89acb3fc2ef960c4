# cobot-sim's own tests: its conversions, the scenario executor, and the real process over DDS.
cobot_test(simproc_convert_test SRCS convert_test.cc DEPS cobot_sim_dds)
cobot_test(simproc_executor_test SRCS executor_test.cc DEPS cobot_sim_dds)
cobot_test(simproc_process_test SRCS process_test.cc DEPS cobot_sim_dds TIMEOUT 180)
add_dependencies(simproc_process_test cobot-sim)
