# What every process shares: task model, building map, travel-time oracle, time, config, logging.
cobot_library(cobot_common
  SRCS geometry.cc time.cc clock_guard.cc utf8.cc task.cc booking.cc accounts.cc fleet.cc map.cc wall_grid.cc travel_oracle.cc svg.cc map_svg.cc schedule_svg.cc config.cc log.cc
  DEPS Eigen3::Eigen yaml-cpp spdlog::spdlog Threads::Threads)
target_compile_definitions(cobot_common PRIVATE COBOT_DEFAULT_MAP="${PROJECT_SOURCE_DIR}/deploy/maps/office_floor.yaml")

add_subdirectory(dds)
