#include "common/dds/options.h"

#include <CLI/CLI.hpp>

#include <cstdlib>

namespace cobot::dds {

std::string defaultProfilesFile() {
  if (const char* env = std::getenv("COBOT_DDS_PROFILES"); env && *env) return env;
  return COBOT_DEFAULT_DDS_PROFILES;
}

DdsOptions defaultDdsOptions() {
  DdsOptions options;
  if (const char* env = std::getenv("COBOT_DOMAIN"); env && *env) {
    char* end = nullptr;
    const long v = std::strtol(env, &end, 10);
    if (end && *end == '\0') options.domain = static_cast<int>(v);
  }
  if (const char* env = std::getenv("COBOT_DDS_PROFILE"); env && *env) options.profile = env;
  options.profiles_file = defaultProfilesFile();
  return options;
}

void addDdsOptions(CLI::App& app, DdsOptions& options) {
  options = defaultDdsOptions();
  app.add_option("--domain", options.domain, "DDS domain id, 0..232 (default: $COBOT_DOMAIN, else 0)")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--profile", options.profile,
                 "DDS participant profile: loopback (one host), udp (LAN/containers), "
                 "discovery_client (via a discovery server)")
      ->capture_default_str();
  app.add_option("--profiles", options.profiles_file, "Fast DDS XML profiles file")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
}

}  // namespace cobot::dds
