#include "common/dds/options.h"

#include <CLI/CLI.hpp>

#include <cstdlib>

namespace cobot::dds {

std::string defaultProfilesFile() {
  if (const char* env = std::getenv("COBOT_DDS_PROFILES"); env && *env) return env;
  return COBOT_DEFAULT_DDS_PROFILES;
}

DdsOptions defaultDdsOptions(const std::string& default_identity) {
  DdsOptions options;
  if (const char* env = std::getenv("COBOT_DOMAIN"); env && *env) {
    char* end = nullptr;
    const long v = std::strtol(env, &end, 10);
    if (end && *end == '\0') options.domain = static_cast<int>(v);
  }
  if (const char* env = std::getenv("COBOT_DDS_PROFILE"); env && *env) options.profile = env;
  options.profiles_file = defaultProfilesFile();
  if (const char* env = std::getenv("COBOT_KEYS"); env && *env) options.keys_dir = env;
  const char* identity = std::getenv("COBOT_IDENTITY");
  options.identity = identity && *identity ? identity : default_identity;
  return options;
}

void addDdsOptions(CLI::App& app, DdsOptions& options, const std::string& default_identity) {
  options = defaultDdsOptions(default_identity);
  app.add_option("--domain", options.domain, "DDS domain id, 0..232 (default: $COBOT_DOMAIN, else 0)")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--profile", options.profile,
                 "DDS participant profile: loopback (one host), loopback_udp (one host, no shared memory), udp "
                 "(LAN/containers), "
                 "discovery_client (via a discovery server); secure, secure_udp: the same with DDS Security")
      ->capture_default_str();
  app.add_option("--keys", options.keys_dir,
                 "secure profiles: the fleet's keys folder, made by deploy/cobot-keys (default: $COBOT_KEYS)");
  app.add_option("--identity", options.identity,
                 "secure profiles: the identity in the keys folder to run as (default: $COBOT_IDENTITY)")
      ->capture_default_str();
  app.add_option("--profiles", options.profiles_file, "Fast DDS XML profiles file")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
}

}  // namespace cobot::dds
