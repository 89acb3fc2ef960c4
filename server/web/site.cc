#include "server/web/site.h"

#include "common/map_svg.h"
#include "common/text.h"
#include "server/web/api.h"

#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <fstream>
#include <sstream>

namespace cobot::web {
namespace {

constexpr const char* kCookie = "cobot_session";
constexpr const char* kJson = "application/json; charset=utf-8";

void send(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(dump(body), kJson);
}

void sendError(httplib::Response& res, const ApiError& e) { send(res, e.http, e.body()); }

std::string cookieValue(const httplib::Request& req, const std::string& name) {
  const std::string header = req.get_header_value("Cookie");
  std::size_t pos = 0;
  while (pos < header.size()) {
    std::size_t end = header.find(';', pos);
    if (end == std::string::npos) end = header.size();
    std::string part = header.substr(pos, end - pos);
    const auto first = part.find_first_not_of(' ');
    part = first == std::string::npos ? "" : part.substr(first);
    if (part.starts_with(name + "=")) return part.substr(name.size() + 1);
    pos = end + 1;
  }
  return {};
}

bool sameName(const std::string& a, const std::string& b) { return equalsIgnoringAsciiCase(a, b); }

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

struct Site::Impl {
  Impl(SiteOptions o, FleetPort& f, LiveHub& h, const Map& m) : options(std::move(o)), fleet(f), hub(h), map(m) {
    if (!options.cert_file.empty() && !options.key_file.empty())
      server = std::make_unique<httplib::SSLServer>(options.cert_file.c_str(), options.key_file.c_str());
    else
      server = std::make_unique<httplib::Server>();
    SvgLayers layers;
    layers.pixelsPerMetre = 20.0;
    map_svg = renderSvg(map, layers);
    map_json = {{"name", map.name()}, {"frame", toJson(svgFrame(map, layers))}, {"places", placesJson(map)["places"]}};
    openapi = readFile(options.static_dir / "openapi.json");
    routes();
  }

  bool https() const { return !options.cert_file.empty() && !options.key_file.empty(); }

  // The signed-in session of a request; for a change, also its CSRF token. Sends the error
  // and returns nullopt when there is none.
  std::optional<Session> session(const httplib::Request& req, httplib::Response& res, bool change) {
    auto s = sessions.find(cookieValue(req, kCookie), SessionTable::Clock::now());
    if (!s) {
      sendError(res, {401, "unauthenticated", "session", "not signed in (or the session ended): sign in again"});
      return std::nullopt;
    }
    if (change && !sameSecret(req.get_header_value("X-CSRF-Token"), s->csrf)) {
      sendError(res, {403, "csrf", "X-CSRF-Token", "the request lacks this session's CSRF token"});
      return std::nullopt;
    }
    return s;
  }
  std::optional<Session> admin(const httplib::Request& req, httplib::Response& res, bool change) {
    auto s = session(req, res, change);
    if (s && !s->administrator) {
      sendError(res, {403, "forbidden", "session", "administrators only"});
      return std::nullopt;
    }
    return s;
  }
  // The JSON object body of a POST; sends the error and returns nullopt when it is not one.
  std::optional<json> body(const httplib::Request& req, httplib::Response& res) {
    const std::string type = req.get_header_value("Content-Type");
    if (!type.starts_with("application/json")) {
      sendError(res, {415, "invalid", "Content-Type", "must be application/json"});
      return std::nullopt;
    }
    auto parsed = parseBody(req.body);
    if (auto* e = std::get_if<ApiError>(&parsed)) {
      sendError(res, *e);
      return std::nullopt;
    }
    return std::get<json>(parsed);
  }

  // Wraps a handler: whatever it throws becomes a JSON error, never a bare 500.
  template <typename F>
  httplib::Server::Handler api(F f) {
    return [f](const httplib::Request& req, httplib::Response& res) {
      try {
        f(req, res);
      } catch (const json::exception& e) {
        sendError(res, {400, "invalid", "body", std::string("unexpected JSON: ") + e.what()});
      } catch (const std::exception& e) {
        sendError(res, {500, "error", "", e.what()});
      }
    };
  }

  void routes();
  void userChange(const httplib::Request& req, httplib::Response& res,
                  const std::variant<UserRequest, ApiError>& parsed, const Session& s);

  SiteOptions options;
  FleetPort& fleet;
  LiveHub& hub;
  const Map& map;
  SessionTable sessions;
  std::unique_ptr<httplib::Server> server;
  std::string map_svg;
  json map_json;
  std::string openapi;
  std::atomic<bool> stopping{false};
  int bound_port = 0;
  std::string error;
};

void Site::Impl::routes() {
  auto& svr = *server;
  const std::size_t threads = options.threads;
  svr.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  svr.set_payload_max_length(options.max_body);
  svr.set_file_extension_and_mimetype_mapping("js", "text/javascript; charset=utf-8");
  svr.set_file_extension_and_mimetype_mapping("css", "text/css; charset=utf-8");
  svr.set_file_extension_and_mimetype_mapping("html", "text/html; charset=utf-8");
  svr.set_file_extension_and_mimetype_mapping("json", "application/json");
  svr.set_default_headers({{"X-Content-Type-Options", "nosniff"},
                           {"Referrer-Policy", "no-referrer"},
                           {"X-Frame-Options", "DENY"},
                           {"Content-Security-Policy",
                            "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
                            "connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'; "
                            "form-action 'self'"}});
  svr.set_mount_point("/", options.static_dir.string());
  svr.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 413) return sendError(res, {413, "too_large", "body", "the request body is too large"});
    if (res.status == 404) return sendError(res, {404, "not_found", "path", "no such resource: " + req.path});
    sendError(res, {res.status, "invalid", "", "bad request"});
  });
  svr.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    sendError(res, {500, "error", "", "internal error"});
  });

  svr.Get("/api/v1/openapi.json",
          [this](const httplib::Request&, httplib::Response& res) { res.set_content(openapi, "application/json"); });
  svr.Get("/api/v1/map.svg", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "max-age=3600");
    res.set_content(map_svg, "image/svg+xml");
  });
  svr.Get("/api/v1/map", api([this](const httplib::Request&, httplib::Response& res) { send(res, 200, map_json); }));
  svr.Get("/api/v1/places",
          api([this](const httplib::Request&, httplib::Response& res) { send(res, 200, placesJson(map)); }));

  svr.Post("/api/v1/login", api([this](const httplib::Request& req, httplib::Response& res) {
             auto b = body(req, res);
             if (!b) return;
             auto parsed = parseLogin(*b);
             if (auto* e = std::get_if<ApiError>(&parsed)) return sendError(res, *e);
             const auto& in = std::get<LoginInput>(parsed);
             auto reply = fleet.login(in.user, in.password);
             if (!reply) return sendError(res, noServer());
             if (reply->status != ReplyStatus::Success) {
               auto e = *errorOf(reply->status, reply->reason, reply->field);
               if (reply->status == ReplyStatus::Unauthorized) e.http = 401;
               return sendError(res, e);
             }
             // A session that was open in this browser ends with the new sign-in.
             if (auto old = sessions.remove(cookieValue(req, kCookie))) fleet.logout(old->token);
             const Session s = sessions.create(reply->token, reply->user, reply->administrator, reply->expires,
                                               SessionTable::Clock::now());
             res.set_header("Set-Cookie", std::string(kCookie) + "=" + s.id + "; Path=/; HttpOnly; SameSite=Strict" +
                                              (https() ? "; Secure" : ""));
             send(res, 200,
                  {{"user", s.user}, {"administrator", s.administrator}, {"expires", s.expires}, {"csrf", s.csrf}});
           }));
  svr.Post("/api/v1/logout", api([this](const httplib::Request& req, httplib::Response& res) {
             auto s = session(req, res, true);
             if (!s) return;
             sessions.remove(s->id);
             const auto reply = fleet.logout(s->token);
             res.set_header("Set-Cookie", std::string(kCookie) + "=; Path=/; Max-Age=0; HttpOnly; SameSite=Strict" +
                                              (https() ? "; Secure" : ""));
             send(res, 200, {{"signed_out", true}, {"revoked", reply && reply->status == ReplyStatus::Success}});
           }));
  svr.Get("/api/v1/me", api([this](const httplib::Request& req, httplib::Response& res) {
            auto s = session(req, res, false);
            if (!s) return;
            send(res, 200,
                 {{"user", s->user}, {"administrator", s->administrator}, {"expires", s->expires}, {"csrf", s->csrf}});
          }));
  svr.Get("/api/v1/fleet", api([this](const httplib::Request& req, httplib::Response& res) {
            if (!session(req, res, false)) return;
            const TimeMs now = fleet.now();
            send(res, 200,
                 {{"server", hub.serverUp()}, {"robots", hub.robots()}, {"now", now}, {"now_iso", formatIso8601(now)}});
          }));

  svr.Post("/api/v1/tasks", api([this](const httplib::Request& req, httplib::Response& res) {
             auto s = session(req, res, true);
             if (!s) return;
             auto b = body(req, res);
             if (!b) return;
             auto parsed = parseBooking(*b, fleet.now(), s->user);
             if (auto* e = std::get_if<ApiError>(&parsed)) return sendError(res, *e);
             auto request = std::get<BookingRequest>(std::move(parsed));
             request.token = s->token;
             const auto reply = fleet.book(request);
             if (!reply) return sendError(res, noServer());
             if (auto e = errorOf(reply->status, reply->reason, reply->field)) {
               if (reply->status == ReplyStatus::Infeasible) {
                 e->extra = {{"earliest_fit", reply->earliest_fit},
                             {"earliest_fit_iso",
                              reply->earliest_fit ? json(formatIso8601(reply->earliest_fit)) : json(nullptr)},
                             {"earliest_fit_proven", reply->earliest_fit_proven},
                             {"no_fit_reason", reply->no_fit_reason}};
               }
               return sendError(res, *e);
             }
             hub.onTaskChanged(reply->task_id, "booked");
             send(res, 201, toJson(*reply));
           }));
  svr.Get("/api/v1/tasks", api([this](const httplib::Request& req, httplib::Response& res) {
            auto s = session(req, res, false);
            if (!s) return;
            const std::string scope = req.has_param("scope") ? req.get_param_value("scope") : "mine";
            if (scope != "mine" && scope != "all")
              return sendError(res, {400, "invalid", "scope", "must be 'mine' or 'all', not '" + scope + "'"});
            if (scope == "all" && !s->administrator)
              return sendError(res, {403, "forbidden", "scope", "all tasks: administrators only"});
            QueryRequest q{.token = s->token,
                           .kind = QueryKind::Tasks,
                           .robot_filter = req.get_param_value("robot"),
                           .status_filter = req.get_param_value("status")};
            const auto reply = fleet.query(q);
            if (!reply) return sendError(res, noServer());
            if (auto e = errorOf(reply->status, reply->reason, reply->status == ReplyStatus::Invalid ? "status" : ""))
              return sendError(res, *e);
            json tasks = json::array();
            for (const auto& t : reply->tasks)
              if (scope == "all" || sameName(t.owner_name, s->user)) tasks.push_back(toJson(t));
            send(res, 200, {{"tasks", tasks}, {"now", reply->server_time}, {"note", reply->reason}});
          }));
  svr.Delete(R"(/api/v1/tasks/([^/]+))", api([this](const httplib::Request& req, httplib::Response& res) {
               auto s = session(req, res, true);
               if (!s) return;
               const auto id = parseTaskId(req.matches[1]);
               if (!id) return sendError(res, {400, "invalid", "id", "a task id is a positive whole number"});
               const auto reply = fleet.cancel({.token = s->token, .task_id = *id});
               if (!reply) return sendError(res, noServer());
               if (auto e = errorOf(reply->status, reply->reason, reply->field)) return sendError(res, *e);
               hub.onTaskChanged(*id, "cancelled");
               send(res, 200, {{"task_id", reply->task_id}, {"owner", reply->owner_name}, {"cancelled", true}});
             }));

  svr.Get("/api/v1/users", api([this](const httplib::Request& req, httplib::Response& res) {
            auto s = admin(req, res, false);
            if (!s) return;
            const auto reply = fleet.query({.token = s->token, .kind = QueryKind::Users});
            if (!reply) return sendError(res, noServer());
            if (auto e = errorOf(reply->status, reply->reason)) return sendError(res, *e);
            json users = json::array();
            for (const auto& u : reply->users) users.push_back(toJson(u));
            send(res, 200, {{"users", users}});
          }));
  svr.Post("/api/v1/users", api([this](const httplib::Request& req, httplib::Response& res) {
             auto s = session(req, res, true);
             if (!s) return;
             auto b = body(req, res);
             if (!b) return;
             userChange(req, res, parseUserAdd(*b), *s);
           }));
  svr.Delete(R"(/api/v1/users/([^/]+))", api([this](const httplib::Request& req, httplib::Response& res) {
               auto s = session(req, res, true);
               if (!s) return;
               userChange(req, res, UserRequest{.op = UserOp::Remove, .name = req.matches[1]}, *s);
             }));
  svr.Post(R"(/api/v1/users/([^/]+)/role)", api([this](const httplib::Request& req, httplib::Response& res) {
             auto s = session(req, res, true);
             if (!s) return;
             auto b = body(req, res);
             if (!b) return;
             userChange(req, res, parseUserRole(req.matches[1], *b), *s);
           }));
  svr.Post(R"(/api/v1/users/([^/]+)/password)", api([this](const httplib::Request& req, httplib::Response& res) {
             auto s = session(req, res, true);
             if (!s) return;
             auto b = body(req, res);
             if (!b) return;
             userChange(req, res, parseUserPassword(req.matches[1], *b), *s);
           }));
  svr.Get("/api/v1/audit", api([this](const httplib::Request& req, httplib::Response& res) {
            auto s = admin(req, res, false);
            if (!s) return;
            auto since = parseTimeParam("since", req.get_param_value("since"), fleet.now(), 0);
            if (auto* e = std::get_if<ApiError>(&since)) return sendError(res, *e);
            const auto reply = fleet.audit({.token = s->token, .since = std::get<TimeMs>(since)});
            if (!reply) return sendError(res, noServer());
            if (auto e = errorOf(reply->status, reply->reason)) return sendError(res, *e);
            json entries = json::array();
            for (const auto& a : reply->entries) entries.push_back(toJson(a));
            send(res, 200, {{"entries", entries}, {"more", reply->more}});
          }));

  svr.Get("/api/v1/robots", api([this](const httplib::Request& req, httplib::Response& res) {
            if (!session(req, res, false)) return;
            json robots = json::array();
            for (const auto& st : hub.statuses()) robots.push_back(toJson(st));
            send(res, 200, {{"robots", robots}, {"fleet", hub.robots()}, {"now", fleet.now()}});
          }));
  svr.Get("/api/v1/schedule", api([this](const httplib::Request& req, httplib::Response& res) {
            if (!session(req, res, false)) return;
            const std::string robot = req.get_param_value("robot");
            json list = json::array();
            for (const auto& sch : hub.schedules())
              if (robot.empty() || sch.robot == robot) list.push_back(toJson(sch));
            if (!robot.empty() && list.empty())
              return sendError(res, {404, "not_found", "robot", "no schedule of robot '" + robot + "' was seen"});
            send(res, 200, {{"schedules", list}, {"now", fleet.now()}});
          }));
  svr.Get("/api/v1/events", [this](const httplib::Request& req, httplib::Response& res) {
    if (!session(req, res, false)) return;
    auto subscription = hub.subscribe(fleet.now());
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Accel-Buffering", "no");
    res.set_chunked_content_provider("text/event-stream",
                                     [this, subscription, first = true](std::size_t, httplib::DataSink& sink) mutable {
                                       if (stopping) {
                                         sink.done();
                                         return true;
                                       }
                                       std::string message;
                                       if (first) {
                                         message = "retry: 1000\n\n";
                                         first = false;
                                       } else if (auto m = subscription->next(std::chrono::milliseconds(500))) {
                                         message = std::move(*m);
                                       } else {
                                         message = ": keep-alive\n\n";
                                       }
                                       return sink.write(message.data(), message.size());
                                     });
  });
}

void Site::Impl::userChange(const httplib::Request&, httplib::Response& res,
                            const std::variant<UserRequest, ApiError>& parsed, const Session& s) {
  if (auto* e = std::get_if<ApiError>(&parsed)) return sendError(res, *e);
  UserRequest request = std::get<UserRequest>(parsed);
  request.token = s.token;
  const auto reply = fleet.manageUser(request);
  if (!reply) return sendError(res, noServer());
  if (auto e = errorOf(reply->status, reply->reason, reply->field)) return sendError(res, *e);
  send(res, 200, {{"done", std::string(toString(request.op))}, {"name", request.name}});
}

Site::Site(SiteOptions options, FleetPort& fleet, LiveHub& hub, const Map& map)
    : impl_(std::make_unique<Impl>(std::move(options), fleet, hub, map)) {}
Site::~Site() { stop(); }

bool Site::bind() {
  auto& i = *impl_;
  if (!i.server->is_valid()) {
    i.error = "cannot load the certificate '" + i.options.cert_file + "' or key '" + i.options.key_file + "'";
    return false;
  }
  if (i.options.port == 0) {
    i.bound_port = i.server->bind_to_any_port(i.options.listen);
    if (i.bound_port <= 0) i.error = "cannot bind " + i.options.listen;
  } else if (i.server->bind_to_port(i.options.listen, i.options.port)) {
    i.bound_port = i.options.port;
  } else {
    i.error = "cannot listen on " + i.options.listen + ":" + std::to_string(i.options.port) + " (in use?)";
  }
  return i.bound_port > 0;
}

int Site::port() const { return impl_->bound_port; }
bool Site::https() const { return impl_->https(); }
std::string Site::url() const {
  return std::string(https() ? "https" : "http") + "://" + impl_->options.listen + ":" + std::to_string(port()) + "/";
}
const std::string& Site::error() const { return impl_->error; }
void Site::run() { impl_->server->listen_after_bind(); }
void Site::stop() {
  impl_->stopping = true;
  if (impl_->server->is_running()) impl_->server->stop();
}

}  // namespace cobot::web
