# The accounts core and the request gate against a real TaskStore and real libsodium; no DDS.
cobot_test(accounts_test SRCS accounts_test.cc DEPS cobot_accounts cobot_secrets SQLite::SQLite3 TIMEOUT 120)
