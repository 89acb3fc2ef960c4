# Local deploys: cobot-launch brings a fleet up from a fleet file (deploy/fleet/). The launcher's
# core (fleet file -> process plan -> supervision state machine -> state file) is pure; the
# POSIX processes and the DDS readiness probes sit beside it.
cobot_library(cobot_launcher
  SRCS launcher/fleet.cc launcher/plan.cc launcher/supervisor.cc launcher/state.cc
  DEPS cobot_common
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
cobot_library(cobot_launcher_posix SRCS launcher/processes.cc DEPS cobot_launcher)
cobot_library(cobot_launcher_dds SRCS launcher/dds/readiness.cc DEPS cobot_launcher cobot_dds)
cobot_executable(cobot-launch SRCS launcher/main.cc
  DEPS cobot_launcher cobot_launcher_posix cobot_launcher_dds cobot_server_config CLI11::CLI11)
# The discovery server the launcher starts for the discovery_client profile.
cobot_executable(cobot-discovery SRCS dds/discovery_server.cc DEPS cobot_dds CLI11::CLI11)

