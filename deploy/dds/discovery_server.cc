// cobot-discovery: the fleet's Fast DDS discovery server, a participant on the SERVER profile
// of deploy/dds/profiles.xml that the discovery_client profile looks for. Flags -> DDS node ->
// run until SIGINT/SIGTERM.
//
// Debian's fast-discovery-server (2.9.1) crashes building a dynamic type from the fleet's
// TypeObjects as soon as a client announces its endpoints; this server registers the fleet's
// types first (cobot::dds::Node does), so it never has to.
#include "common/dds/node.h"
#include "common/dds/options.h"

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>

namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) { g_stop = true; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cobot-discovery: the fleet's Fast DDS discovery server (profile discovery_server; clients use "
      "discovery_client)."};
  cobot::dds::DdsOptions dds;
  cobot::dds::addDdsOptions(app, dds);
  dds.profile = "discovery_server";
  CLI11_PARSE(app, argc, argv);
  try {
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    cobot::dds::Node node(dds, "cobot-discovery");
    std::cout << "cobot-discovery: serving discovery with profile '" << dds.profile << "' from " << dds.profiles_file
              << std::endl;
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  } catch (const std::exception& e) {
    std::cerr << "cobot-discovery: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
