cobot_test(layering_test SRCS layering_test.cc DEPS)
# The tree follows .clang-format (deploy/format.sh rewrites what does not).
add_test(NAME format_check COMMAND ${PROJECT_SOURCE_DIR}/deploy/format.sh --check)
set_tests_properties(format_check PROPERTIES LABELS unit TIMEOUT 120)
