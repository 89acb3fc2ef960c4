# Booking load over DDS against a real cobot-server (issue 7); figures in benchmarks/RESULTS.md.
cobot_benchmark(booking_load SRCS booking_load.cc DEPS cobot_dds cobot_scheduling_bench CLI11::CLI11)
add_dependencies(booking_load cobot-server)
