cmake_minimum_required(VERSION 3.25)
project(cobot_fleet LANGUAGES C CXX VERSION 0.1.0)

# CoBot fleet: a scheduling server, robots and a simulator talking over Fast DDS.
# Layout: idl/ (wire types) common/ server/ robot/ sim/ deploy/ tests/ benchmarks/.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CobotDependencies)
include(CobotHelpers)

enable_testing()

set(COBOT_DDS_PROFILES_FILE ${PROJECT_SOURCE_DIR}/deploy/dds/profiles.xml)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(server)
add_subdirectory(robot)
add_subdirectory(sim)
add_subdirectory(deploy)
add_subdirectory(tests)
add_subdirectory(benchmarks)
