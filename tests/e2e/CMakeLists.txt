# End-to-end tests: cobot-server + cobot-sim + cobot-robot processes over DDS, on the sim clock.

# tests/CMakeLists.txt does not list tests/simproc (cobot-sim's own tests): bring it in here
# unless it was added there.
if(NOT TARGET simproc_convert_test)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../simproc ${CMAKE_CURRENT_BINARY_DIR}/../simproc)
endif()
