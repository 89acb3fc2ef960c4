// How every executable chooses its DDS domain and participant profile: --domain N (default
// $COBOT_DOMAIN, else 0), --profile NAME (one of kShippedProfiles),
// --profiles FILE, and for the secure profiles the fleet's keys (--keys DIR, made by
// deploy/cobot-keys) and the identity in them this process runs as (--identity NAME).
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <string_view>

namespace CLI {
class App;
}

namespace cobot::dds {

// The participant profiles of deploy/dds/profiles.xml (header-only: the launcher's pure core
// checks fleet files with it).
inline constexpr std::array<std::string_view, 6> kShippedProfiles{"loopback",         "loopback_udp", "udp",
                                                                  "discovery_client", "secure",       "secure_udp"};
inline bool isShippedProfile(std::string_view name) {
  return std::find(kShippedProfiles.begin(), kShippedProfiles.end(), name) != kShippedProfiles.end();
}
// "loopback, loopback_udp, ...", for messages that name them.
inline std::string shippedProfileList() {
  std::string out;
  for (auto p : kShippedProfiles) out += (out.empty() ? "" : ", ") + std::string(p);
  return out;
}

struct DdsOptions {
  int domain = 0;
  std::string profile = "loopback";
  std::string profiles_file;  // empty: the installed deploy/dds/profiles.xml
  // Secure profiles only: the keys folder and the identity (DIR/identities/NAME) to run as.
  std::string keys_dir;
  std::string identity;
};

// Defaults from the environment: COBOT_DOMAIN, COBOT_DDS_PROFILE, COBOT_DDS_PROFILES,
// COBOT_KEYS and COBOT_IDENTITY; the identity falls back to `default_identity`.
DdsOptions defaultDdsOptions(const std::string& default_identity = "");
// Adds --domain, --profile, --profiles, --keys and --identity to a command line, with the
// defaults above.
void addDdsOptions(CLI::App& app, DdsOptions& options, const std::string& default_identity = "");
std::string defaultProfilesFile();

}  // namespace cobot::dds
