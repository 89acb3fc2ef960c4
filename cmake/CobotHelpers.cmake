# One small helper per kind of target. Warnings live here and nowhere else.

add_library(cobot_warnings INTERFACE)
target_compile_options(cobot_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter -Wno-missing-field-initializers)

# Include root: headers are included as "common/task.h", "server/scheduling/scheduler.h", ...
set(COBOT_INCLUDE_ROOT ${PROJECT_SOURCE_DIR})

# cobot_library(NAME SRCS a.cc ... DEPS lib ... [PRIVATE_DEPS lib ...])
function(cobot_library name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SRCS})
  target_include_directories(${name} PUBLIC ${COBOT_INCLUDE_ROOT})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE cobot_warnings ${ARG_PRIVATE_DEPS})
endfunction()

# cobot_executable(NAME SRCS ... DEPS ...): lands in build/bin.
function(cobot_executable name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SRCS})
  target_link_libraries(${name} PRIVATE cobot_warnings ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

# Each test binary is one ctest test with a DDS domain id of its own (COBOT_DOMAIN), so that
# `ctest -j` never lets two DDS tests hear each other. Domains stay below 100 (FASTDDS.md).
set_property(GLOBAL PROPERTY COBOT_NEXT_TEST_DOMAIN 10)

# cobot_test(NAME SRCS ... DEPS ... [LABELS l ...] [TIMEOUT s])
function(cobot_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SRCS;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SRCS})
  target_link_libraries(${name} PRIVATE cobot_warnings ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE COBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             COBOT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  get_property(domain GLOBAL PROPERTY COBOT_NEXT_TEST_DOMAIN)
  math(EXPR next "${domain} + 1")
  if(next GREATER 99)
    message(FATAL_ERROR "more DDS test binaries than domain ids 10..99")
  endif()
  set_property(GLOBAL PROPERTY COBOT_NEXT_TEST_DOMAIN ${next})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "COBOT_DOMAIN=${domain};COBOT_BIN_DIR=${PROJECT_BINARY_DIR}/bin"
    TIMEOUT ${ARG_TIMEOUT}
    LABELS "${ARG_LABELS}")
endfunction()

# cobot_benchmark(NAME SRCS ... DEPS ...): Google Benchmark binaries in build/benchmarks.
function(cobot_benchmark name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SRCS})
  target_link_libraries(${name} PRIVATE cobot_warnings ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE COBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
endfunction()
