# cobot-server's DDS adapter.
cobot_library(cobot_server_dds
  SRCS server_node.cc
  DEPS cobot_accounts cobot_dds)
