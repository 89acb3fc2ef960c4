# The robot process's parts; each is added once it exists.
foreach(part navigation localization dialog executive dds)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

if(TARGET cobot_robot_dds)
  cobot_executable(cobot-robot SRCS main.cc DEPS cobot_robot_dds CLI11::CLI11)
endif()
