# The task database (SQLite): tasks, event log, users and their accounts (passwords, sessions,
# attempts, audit log), notice outbox, remembered replies.
cobot_library(cobot_store
  SRCS task_store.cc account_store.cc users_file.cc
  DEPS cobot_common
  PRIVATE_DEPS SQLite::SQLite3 nlohmann_json::nlohmann_json)
