# cobot-web: the booking website. Pure cores (api: JSON <-> core types; sessions; live: the SSE
# fan-out), the HTTP adapter (site, cpp-httplib), the DDS adapter (dds/fleet_link) and main.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)  # Debian's libcpp-httplib-dev, with OpenSSL
cobot_library(cobot_web_core SRCS api.cc sessions.cc live.cc DEPS cobot_common nlohmann_json::nlohmann_json PkgConfig::SODIUM)
cobot_library(cobot_web_site SRCS site.cc DEPS cobot_web_core PkgConfig::HTTPLIB)
cobot_library(cobot_web_dds SRCS dds/fleet_link.cc DEPS cobot_web_core cobot_dds cobot_sim_dds)
cobot_executable(cobot-web SRCS main.cc DEPS cobot_web_site cobot_web_dds CLI11::CLI11)
target_compile_definitions(cobot-web PRIVATE COBOT_WEB_STATIC_DIR="${CMAKE_CURRENT_SOURCE_DIR}/static")
