# The launcher: fleet files, the process plan, the supervision state machine and the state file
# (pure, fast); the compose file checked by Debian's docker-compose (skips when absent); and
# one real `cobot-launch up` / restart / `down` of a server-only fleet.
cobot_test(deploy_launcher_test
  SRCS fleet_test.cc plan_test.cc supervisor_test.cc state_test.cc
  DEPS cobot_launcher
  LABELS unit)
target_compile_definitions(deploy_launcher_test PRIVATE COBOT_DEFAULT_MAP="${PROJECT_SOURCE_DIR}/deploy/maps/office_floor.yaml")

cobot_test(deploy_compose_test SRCS compose_test.cc DEPS cobot_common LABELS unit)

cobot_test(deploy_launch_test SRCS launch_test.cc DEPS cobot_common nlohmann_json::nlohmann_json
  LABELS e2e TIMEOUT 120)
add_dependencies(deploy_launch_test cobot-launch cobot-discovery cobot-server cobotctl)
