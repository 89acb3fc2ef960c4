# The robot process's parts: the cores (navigation, localization, dialog, executive, and the
# robot core over them), the DDS adapter, and cobot-robot.
foreach(part navigation localization dialog executive core dds)
  add_subdirectory(${part})
endforeach()

cobot_executable(cobot-robot SRCS main.cc DEPS cobot_robot_dds CLI11::CLI11)
# It reads the dialog's intent model, which the build trains (robot/dialog/CMakeLists.txt).
add_dependencies(cobot-robot cobot_intent_model)
