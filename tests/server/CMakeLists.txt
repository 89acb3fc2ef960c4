# A real cobot-server process with real cobotctl processes over DDS on the test's domain.
cobot_test(server_test SRCS server_test.cc DEPS cobot_dds nlohmann_json::nlohmann_json SQLite::SQLite3 TIMEOUT 240)
# ctest must never run stale binaries.
add_dependencies(server_test cobot-server cobotctl)

