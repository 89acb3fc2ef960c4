# The DDS adapter layer shared by every process: participant from XML profiles, typed
# writers/readers, request/reply, conversions. The only common code that sees Fast DDS.
cobot_library(cobot_dds
  SRCS node.cc options.cc convert.cc validate.cc fleet_client.cc clock_follower.cc dialog_link.cc
  DEPS cobot_common cobot_idl CLI11::CLI11)
target_compile_definitions(cobot_dds PRIVATE COBOT_DEFAULT_DDS_PROFILES="${COBOT_DDS_PROFILES_FILE}")
