// The website's JSON API (/api/v1) as pure functions of core types, without HTTP or DDS:
// reading a request body into a core request (only the JSON's shape and types are checked
// here, each problem naming its field; what the values mean -- places, windows, sizes, who may
// do what -- is the server's validation, whose reason and field are passed through), writing
// core replies, tasks, statuses and schedules as JSON, and the HTTP status of each reply.
// The OpenAPI document (static/openapi.json) describes exactly these shapes.
#pragma once

#include "common/accounts.h"
#include "common/booking.h"
#include "common/fleet.h"
#include "common/map.h"
#include "common/map_svg.h"
#include "common/time.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace cobot::web {

using nlohmann::json;

// A problem with a request, as the API reports it: an HTTP status and a JSON error body
// {"error": {"status", "field", "reason", ...}}.
struct ApiError {
  int http = 400;
  std::string status = "invalid";  // "invalid", "unauthorized", "forbidden", "not_found", "no_server", ...
  std::string field;               // the offending field ("body", "type", "stops[1].place", ...)
  std::string reason;
  json extra = json::object();  // merged into the error object (earliest_fit, ...)
  json body() const;
};

// Parses a request body as a JSON object; garbage, or anything but an object, is a 400 naming "body".
std::variant<json, ApiError> parseBody(const std::string& text);

// Text at `key` of `body`: absent -> `fallback` (or an error naming `key` when required);
// present but not a string -> an error naming `key`.
std::variant<std::string, ApiError> stringField(const json& body, const std::string& key, bool required,
                                                const std::string& fallback = "");

struct LoginInput {
  std::string user;
  std::string password;
};
std::variant<LoginInput, ApiError> parseLogin(const json& body);

// A booking from the API: {type, to, from, object, message, stops:[{action, place, object}],
// start, end (ISO 8601, "+10m" relative to `now`, or epoch ms), mode ("window", "now",
// "after_current"), robot, owner, email, priority}. The window defaults to [now, start + 1 h),
// as cobotctl's. The owner defaults to the signed-in user (the server decides who may book
// for whom).
std::variant<BookingRequest, ApiError> parseBooking(const json& body, TimeMs now, const std::string& signed_in_user);

// A user change (administrators; the server decides): add {name, email, password, administrator},
// role {role: "user"|"administrator"}, password {password}.
std::variant<UserRequest, ApiError> parseUserAdd(const json& body);
std::variant<UserRequest, ApiError> parseUserRole(const std::string& name, const json& body);
std::variant<UserRequest, ApiError> parseUserPassword(const std::string& name, const json& body);

// A task id from a path segment: digits only, > 0.
std::optional<TaskId> parseTaskId(const std::string& text);
// A time query parameter (ISO 8601, epoch ms or relative); empty -> `fallback`.
std::variant<TimeMs, ApiError> parseTimeParam(const std::string& field, const std::string& text, TimeMs now,
                                              TimeMs fallback);

// The API's name of a field the server named in its wire terms ("destination" -> "to",
// "object_name" -> "object", "stops[1].object_name" -> "stops[1].object", "secret" -> "password").
std::string apiField(const std::string& server_field);

// The HTTP status and error of a reply that was not a success (Success -> nullopt); its field is
// the API's name (apiField), the server's own is kept as "server_field".
std::optional<ApiError> errorOf(ReplyStatus status, const std::string& reason, const std::string& field = "");
// No reply from the server within the timeout: 503.
ApiError noServer();

// JSON of core values. Times are epoch milliseconds (0: not set) with an ISO 8601 twin ("..._iso").
json toJson(const Task& task);
json toJson(const RobotStatus& status);
json toJson(const RobotSchedule& schedule);
json toJson(const UserInfo& user);
json toJson(const AuditEntry& entry);
json toJson(const BookingReply& reply);  // a success's body
// Every place with its names, for the booking form's suggestions.
json placesJson(const Map& map);
// The map's drawing frame of common/map_svg.h (where its picture puts map coordinates).
json toJson(const SvgFrame& frame);

// `j` as text, never throwing (strings from outside were validated, but a bad byte becomes U+FFFD).
std::string dump(const json& j);

}  // namespace cobot::web
