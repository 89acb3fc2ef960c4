// cobot-web: the booking website and live map of the fleet. A client of cobot-server on the
// bus (its own identity on a secure bus, like cobotctl), serving the pages of server/web/static,
// the JSON API under /api/v1 and live updates (Server-Sent Events) on 127.0.0.1 by default.
// Skeleton: flags -> options -> hub + DDS link + HTTP site -> serve until a signal.
#include "common/dds/options.h"
#include "common/log.h"
#include "common/map.h"
#include "server/web/dds/fleet_link.h"
#include "server/web/live.h"
#include "server/web/site.h"

#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>
#include <thread>

namespace {
cobot::web::Site* g_site = nullptr;
void onSignal(int) {
  if (g_site) g_site->stop();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cobot-web: the fleet's booking website and live map (HTTP on 127.0.0.1 by default)"};
  cobot::web::FleetLinkOptions link;
  cobot::dds::addDdsOptions(app, link.dds, "web");
  cobot::web::SiteOptions site;
  site.static_dir = COBOT_WEB_STATIC_DIR;
  std::string map_file = cobot::defaultMapPath().string();
  double timeout_s = 5.0;
  app.add_option("--listen", site.listen, "address to listen on (loopback by default)")->capture_default_str();
  app.add_option("--port", site.port, "TCP port (0: any free one)")->capture_default_str()->envname("COBOT_WEB_PORT");
  app.add_option("--cert", site.cert_file, "HTTPS: certificate (PEM); with --key")->check(CLI::ExistingFile);
  app.add_option("--key", site.key_file, "HTTPS: private key (PEM); with --cert")->check(CLI::ExistingFile);
  app.add_option("--static", site.static_dir, "folder of the pages")->capture_default_str();
  app.add_option("--map", map_file, "building map (YAML)")->capture_default_str();
  app.add_option("--timeout", timeout_s, "seconds to wait for the server's reply")->capture_default_str();
  app.add_option("--rate", link.tick_hz, "live pose updates per second at most")->capture_default_str();
  app.add_option("--max-body", site.max_body, "bytes a request body may have")->capture_default_str();
  app.add_option("--threads", site.threads, "HTTP worker threads (each open live page holds one)")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (site.cert_file.empty() != site.key_file.empty()) {
    std::cerr << "cobot-web: give both --cert and --key for HTTPS\n";
    return 2;
  }
  link.timeout = std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));

  auto loaded = cobot::loadMap(map_file);
  if (auto* error = std::get_if<cobot::MapError>(&loaded)) {
    std::cerr << "cobot-web: " << error->message() << "\n";
    return 2;
  }
  const auto& map = std::get<cobot::Map>(loaded);
  try {
    cobot::log::init("cobot-web");
    cobot::web::LiveHub hub;
    cobot::web::FleetLink fleet(link, hub);
    cobot::web::Site web(site, fleet, hub, map);
    if (!web.bind()) {
      std::cerr << "cobot-web: " << web.error() << "\n";
      return 1;
    }
    g_site = &web;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::cout << "cobot-web: serving " << web.url() << " (DDS domain " << link.dds.domain << ", profile '"
              << link.dds.profile << "')" << std::endl;
    web.run();
    g_site = nullptr;
    std::cout << "cobot-web: stopped" << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "cobot-web: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
