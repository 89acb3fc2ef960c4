# The secure bus (DDS Security with the fleet's keys from deploy/cobot-keys): a real cobot-server
# on the `secure` profile and participants of several identities, and of none.
cobot_test(secure_bus_test SRCS secure_bus_test.cc DEPS cobot_dds TIMEOUT 180 LABELS security)
add_dependencies(secure_bus_test cobot-server)
