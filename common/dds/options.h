// How every executable chooses its DDS domain and participant profile: --domain N (default
// $COBOT_DOMAIN, else 0), --profile NAME (loopback, udp, discovery_client) and --profiles FILE.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace cobot::dds {

struct DdsOptions {
  int domain = 0;
  std::string profile = "loopback";
  std::string profiles_file;  // empty: the installed deploy/dds/profiles.xml
};

// Defaults from the environment: COBOT_DOMAIN, COBOT_DDS_PROFILE, COBOT_DDS_PROFILES.
DdsOptions defaultDdsOptions();
// Adds --domain, --profile and --profiles to a command line, with the defaults above.
void addDdsOptions(CLI::App& app, DdsOptions& options);
std::string defaultProfilesFile();

}  // namespace cobot::dds
