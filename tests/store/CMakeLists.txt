cobot_test(store_test SRCS store_test.cc DEPS cobot_store cobot_common SQLite::SQLite3 TIMEOUT 60)
