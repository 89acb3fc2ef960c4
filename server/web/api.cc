#include "server/web/api.h"

#include "common/task_json.h"

#include <charconv>

namespace cobot::web {
namespace {

ApiError bad(std::string field, std::string reason) {
  return ApiError{.http = 400, .status = "invalid", .field = std::move(field), .reason = std::move(reason)};
}

std::string typeName(const json& j) { return j.type_name(); }

// A time field of a booking: a string (ISO 8601, relative, epoch ms as text) or a number of ms.
std::variant<std::optional<TimeMs>, ApiError> timeField(const json& body, const std::string& key, TimeMs now) {
  if (!body.contains(key) || body[key].is_null()) return std::optional<TimeMs>{};
  const json& v = body[key];
  if (v.is_number_integer()) return std::optional<TimeMs>(v.get<TimeMs>());
  if (!v.is_string())
    return bad(key, "must be a time (ISO 8601 like 2026-12-12T14:30, +10m, or epoch ms), not " + typeName(v));
  const auto text = v.get<std::string>();
  if (text.empty()) return std::optional<TimeMs>{};
  auto parsed = parseTime(text, now);
  if (!parsed) return bad(key, "cannot read time '" + text + "' (ISO 8601 like 2026-12-12T14:30, or +10m)");
  return parsed;
}

}  // namespace

json ApiError::body() const {
  json e = {{"status", status}, {"reason", reason}};
  if (!field.empty()) e["field"] = field;
  for (auto it = extra.begin(); it != extra.end(); ++it) e[it.key()] = it.value();
  return {{"error", e}};
}

std::variant<json, ApiError> parseBody(const std::string& text) {
  if (text.empty()) return bad("body", "a JSON object is required");
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) return bad("body", "not valid JSON");
  if (!j.is_object()) return bad("body", "must be a JSON object, not " + typeName(j));
  return j;
}

std::variant<std::string, ApiError> stringField(const json& body, const std::string& key, bool required,
                                                const std::string& fallback) {
  if (!body.contains(key) || body[key].is_null()) {
    if (required) return bad(key, "is required");
    return fallback;
  }
  if (!body[key].is_string()) return bad(key, "must be a string, not " + typeName(body[key]));
  return body[key].get<std::string>();
}

#define COBOT_TAKE(var, expr)                               \
  auto var##_r = (expr);                                    \
  if (auto* e = std::get_if<ApiError>(&var##_r)) return *e; \
  auto var = std::move(std::get<0>(var##_r))

std::variant<LoginInput, ApiError> parseLogin(const json& body) {
  COBOT_TAKE(user, stringField(body, "user", true));
  COBOT_TAKE(password, stringField(body, "password", true));
  if (user.empty()) return bad("user", "is required");
  return LoginInput{user, password};
}

std::variant<BookingRequest, ApiError> parseBooking(const json& body, TimeMs now, const std::string& signed_in_user) {
  BookingRequest r;
  COBOT_TAKE(type_text, stringField(body, "type", true));
  const auto type = parseTaskType(type_text);
  if (!type)
    return bad("type", "unknown task type '" + type_text +
                           "' (GoToLocation, DeliverObject, DeliverMessage, Telepresence, MultiObjectDeliver)");
  Task& t = r.task;
  t.type = *type;
  COBOT_TAKE(to, stringField(body, "to", false));
  COBOT_TAKE(from, stringField(body, "from", false));
  COBOT_TAKE(object, stringField(body, "object", false));
  COBOT_TAKE(message, stringField(body, "message", false));
  COBOT_TAKE(owner, stringField(body, "owner", false));
  COBOT_TAKE(email, stringField(body, "email", false));
  COBOT_TAKE(robot, stringField(body, "robot", false));
  COBOT_TAKE(mode, stringField(body, "mode", false, "window"));
  t.destination = to;
  t.start_location = from;
  t.object = object;
  t.message = message;
  t.owner_name = owner.empty() ? signed_in_user : owner;
  t.owner_email = email;
  if (mode == "window")
    r.mode = BookingMode::Window;
  else if (mode == "now")
    r.mode = BookingMode::Now;
  else if (mode == "after_current")
    r.mode = BookingMode::AfterCurrent;
  else
    return bad("mode", "must be 'window', 'now' or 'after_current', not '" + mode + "'");
  if (r.mode != BookingMode::Window && robot.empty()) return bad("robot", "is required for mode '" + mode + "'");
  r.robot = robot;
  if (body.contains("priority") && !body["priority"].is_null()) {
    const json& p = body["priority"];
    if (!p.is_number_integer()) return bad("priority", "must be an integer, not " + typeName(p));
    const auto v = p.get<std::int64_t>();
    if (v < -1000 || v > 1000) return bad("priority", "out of range");
    t.priority = static_cast<int>(v);
  }
  if (body.contains("stops") && !body["stops"].is_null()) {
    const json& stops = body["stops"];
    if (!stops.is_array()) return bad("stops", "must be an array, not " + typeName(stops));
    // The server bounds the count (TaskLimits::max_stops); this only keeps a huge array from
    // being copied into a request the wire would refuse.
    if (stops.size() > 1000) return bad("stops", "too many stops");
    for (std::size_t i = 0; i < stops.size(); ++i) {
      const std::string at = "stops[" + std::to_string(i) + "]";
      if (!stops[i].is_object()) return bad(at, "must be an object {action, place, object}");
      COBOT_TAKE(action_text, stringField(stops[i], "action", true));
      COBOT_TAKE(place, stringField(stops[i], "place", true));
      COBOT_TAKE(stop_object, stringField(stops[i], "object", false));
      const auto action = parseStopAction(action_text);
      if (!action) return bad(at + ".action", "must be 'pickup' or 'dropoff', not '" + action_text + "'");
      t.stops.push_back({place, *action, stop_object});
    }
  }
  COBOT_TAKE(start, timeField(body, "start", now));
  COBOT_TAKE(end, timeField(body, "end", now));
  t.window_start = start.value_or(now);
  if (end) {
    t.window_end = *end;
  } else {
    const auto sum = addTimes(t.window_start, kHourMs);
    if (!sum) return bad("start", "out of range");
    t.window_end = *sum;
  }
  return r;
}

std::variant<UserRequest, ApiError> parseUserAdd(const json& body) {
  UserRequest r{.op = UserOp::Add};
  COBOT_TAKE(name, stringField(body, "name", true));
  COBOT_TAKE(email, stringField(body, "email", true));
  COBOT_TAKE(password, stringField(body, "password", true));
  r.name = name;
  r.email = email;
  r.secret = password;
  if (body.contains("administrator") && !body["administrator"].is_null()) {
    if (!body["administrator"].is_boolean()) return bad("administrator", "must be true or false");
    r.administrator = body["administrator"].get<bool>();
  }
  return r;
}

std::variant<UserRequest, ApiError> parseUserRole(const std::string& name, const json& body) {
  COBOT_TAKE(role, stringField(body, "role", true));
  if (role != "user" && role != "administrator")
    return bad("role", "must be 'user' or 'administrator', not '" + role + "'");
  return UserRequest{.op = UserOp::Role, .name = name, .administrator = role == "administrator"};
}

std::variant<UserRequest, ApiError> parseUserPassword(const std::string& name, const json& body) {
  COBOT_TAKE(password, stringField(body, "password", true));
  return UserRequest{.op = UserOp::Password, .name = name, .secret = password};
}

#undef COBOT_TAKE

std::optional<TaskId> parseTaskId(const std::string& text) {
  if (text.empty() || text.size() > 18) return std::nullopt;
  TaskId id = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec != std::errc() || ptr != text.data() + text.size() || id <= 0) return std::nullopt;
  return id;
}

std::variant<TimeMs, ApiError> parseTimeParam(const std::string& field, const std::string& text, TimeMs now,
                                              TimeMs fallback) {
  if (text.empty()) return fallback;
  auto t = parseTime(text, now);
  if (!t) return bad(field, "cannot read time '" + text + "' (ISO 8601 like 2026-12-12T14:30, or epoch ms)");
  return *t;
}

std::string apiField(const std::string& server_field) {
  static const std::pair<const char*, const char*> kNames[] = {
      {"destination", "to"},  {"start_location", "from"}, {"object_name", "object"}, {"start_time", "start"},
      {"end_time", "end"},    {"owner_name", "owner"},    {"owner_email", "email"},  {"task_type", "type"},
      {"secret", "password"}, {"window", "start"}};
  std::string prefix, leaf = server_field;
  if (const auto dot = server_field.rfind('.'); dot != std::string::npos) {
    prefix = server_field.substr(0, dot + 1);
    leaf = server_field.substr(dot + 1);
  }
  for (const auto& [wire, api] : kNames)
    if (leaf == wire) return prefix + api;
  return server_field;
}

std::optional<ApiError> errorOf(ReplyStatus status, const std::string& reason, const std::string& server_field) {
  std::optional<ApiError> e;
  switch (status) {
    case ReplyStatus::Success: return std::nullopt;
    case ReplyStatus::Invalid: e = ApiError{422, "invalid", "", reason}; break;
    case ReplyStatus::Infeasible: e = ApiError{409, "infeasible", "", reason}; break;
    case ReplyStatus::Unauthorized: e = ApiError{403, "unauthorized", "", reason}; break;
    case ReplyStatus::NotFound: e = ApiError{404, "not_found", "", reason}; break;
    case ReplyStatus::Error: e = ApiError{502, "error", "", reason.empty() ? "the server failed" : reason}; break;
  }
  if (!server_field.empty()) {
    e->field = apiField(server_field);
    e->extra["server_field"] = server_field;
  }
  return e;
}

ApiError noServer() { return ApiError{503, "no_server", "", "no cobot-server answered on the bus; try again shortly"}; }

json toJson(const Task& t) {
  json j = taskJson(t, [](TimeMs ms) { return ms; });
  for (const char* field : {"window_start", "window_end", "planned_start", "planned_end"})
    j[std::string(field) + "_iso"] = isoOrNull(j[field].get<TimeMs>());
  return j;
}

json toJson(const RobotStatus& s) {
  return {{"robot", s.robot},
          {"stamp", s.stamp},
          {"x", s.pose.x},
          {"y", s.pose.y},
          {"theta", s.pose.theta},
          {"confidence", s.pose_confidence},
          {"mode", toString(s.mode)},
          {"task", s.current_task},
          {"task_type", s.current_task ? json(toString(s.current_task_type)) : json(nullptr)},
          {"action", s.current_action},
          {"destination", s.destination},
          {"eta", s.eta},
          {"carrying", s.objects_carried},
          {"revision", s.schedule_revision}};
}

json toJson(const RobotSchedule& s) {
  json tasks = json::array();
  for (const auto& t : s.tasks) tasks.push_back(toJson(t));
  return {{"robot", s.robot}, {"revision", s.revision}, {"computed_at", s.computed_at}, {"tasks", tasks}};
}

json toJson(const UserInfo& u) { return {{"name", u.name}, {"email", u.email}, {"administrator", u.administrator}}; }

json toJson(const AuditEntry& e) {
  return {{"seq", e.seq},     {"time", e.time},    {"time_iso", isoOrNull(e.time)},
          {"kind", e.kind},   {"who", e.who},      {"identity", e.identity},
          {"robot", e.robot}, {"detail", e.detail}};
}

json toJson(const BookingReply& r) {
  return {{"task_id", r.task_id},
          {"robot", r.robot},
          {"planned_start", r.planned_start},
          {"planned_end", r.planned_end},
          {"planned_start_iso", isoOrNull(r.planned_start)},
          {"planned_end_iso", isoOrNull(r.planned_end)}};
}

json placesJson(const Map& map) {
  json list = json::array();
  for (const auto& p : map.places())
    list.push_back({{"id", p.id},
                    {"name", p.name},
                    {"kind", toString(p.kind)},
                    {"aliases", p.aliases},
                    {"occupant", p.occupant},
                    {"x", p.pose.x},
                    {"y", p.pose.y}});
  return {{"map", map.name()}, {"places", list}};
}

json toJson(const SvgFrame& f) {
  return {{"origin_x", f.origin_x}, {"top", f.top}, {"scale", f.scale}, {"width", f.width}, {"height", f.height}};
}

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

}  // namespace cobot::web
