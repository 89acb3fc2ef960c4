cobot_test(notify_test SRCS notify_test.cc
  DEPS cobot_notify cobot_store cobot_common nlohmann_json::nlohmann_json SQLite::SQLite3 TIMEOUT 60)
