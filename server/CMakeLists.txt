# cobot-server: scheduling/ (pure solver core), store/ (SQLite), notify/, booking/ (the
# scheduling agent's core), dds/ (its adapter), main; and cobotctl/, the command-line client.
foreach(part scheduling store notify booking accounts dds web)
  add_subdirectory(${part})
endforeach()

cobot_library(cobot_server_config SRCS config.cc DEPS cobot_booking cobot_accounts cobot_notify)
cobot_executable(cobot-server SRCS main.cc DEPS cobot_server_config cobot_server_dds cobot_accounts cobot_store cobot_notify CLI11::CLI11)

cobot_library(cobot_ctl_output SRCS cobotctl/output.cc cobotctl/credentials.cc DEPS cobot_common cobot_scheduling PRIVATE_DEPS nlohmann_json::nlohmann_json)
cobot_executable(cobotctl SRCS cobotctl/main.cc DEPS cobot_ctl_output cobot_secrets cobot_dds CLI11::CLI11 nlohmann_json::nlohmann_json)
