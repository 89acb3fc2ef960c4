// cobot-web's HTTP adapter (cpp-httplib): the pages in static/, the JSON API under /api/v1
// (server/web/api.h for its shapes, static/openapi.json for its description) and the live
// stream (/api/v1/events, Server-Sent Events from the LiveHub). Sessions are HttpOnly,
// SameSite=Strict cookies (Secure over HTTPS); every POST and DELETE of a signed-in page must
// carry the session's CSRF token in X-CSRF-Token, and every POST a JSON body (which a form of
// another site cannot send, so sign-in is safe from cross-site forms too).
#pragma once

#include "common/map.h"
#include "server/web/fleet_port.h"
#include "server/web/live.h"
#include "server/web/sessions.h"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

namespace cobot::web {

struct SiteOptions {
  std::string listen = "127.0.0.1";
  int port = 8080;  // 0: any free port (port() says which)
  std::filesystem::path static_dir;
  std::string cert_file, key_file;   // both: HTTPS
  std::size_t max_body = 64 * 1024;  // bytes of a request body
  std::size_t threads = 64;          // each open live stream holds one
};

class Site {
 public:
  Site(SiteOptions options, FleetPort& fleet, LiveHub& hub, const Map& map);
  ~Site();
  // Binds the address; false (with the reason in error()) when it cannot.
  bool bind();
  int port() const;
  bool https() const;
  std::string url() const;
  const std::string& error() const;
  // Serves until stop().
  void run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::web
