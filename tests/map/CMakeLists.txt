cobot_test(map_test SRCS map_test.cc map_svg_test.cc schedule_svg_test.cc DEPS cobot_common TIMEOUT 60)
cobot_test(travel_oracle_test SRCS travel_oracle_test.cc DEPS cobot_common Threads::Threads TIMEOUT 120)
