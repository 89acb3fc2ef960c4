# A real cobot-server process with real cobotctl processes over DDS on the test's domain.
cobot_test(server_test SRCS server_test.cc DEPS cobot_dds nlohmann_json::nlohmann_json TIMEOUT 180)
# ctest must never run stale binaries.
add_dependencies(server_test cobot-server cobotctl)

# tests/CMakeLists.txt does not list `booking` among its areas; its unit tests are added here.
if(NOT TARGET booking_service_test)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/booking ${PROJECT_BINARY_DIR}/tests/booking)
endif()
