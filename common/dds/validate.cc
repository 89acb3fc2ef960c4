#include "common/dds/validate.h"

#include "common/dds/limits.h"
#include "common/log.h"
#include "common/throttle.h"
#include "common/time.h"
#include "common/utf8.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace cobot::dds {
namespace {

using namespace limits;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string item(std::string_view list, std::size_t i) { return std::string(list) + "[" + std::to_string(i) + "]"; }
std::string member(std::string_view prefix, std::string_view field) {
  return prefix.empty() ? std::string(field) : std::string(prefix) + "." + std::string(field);
}

// Collects the first problem of a sample; every check after it does nothing.
class Check {
 public:
  enum class Text { Line, Free };  // Free: newlines and tabs allowed

  std::optional<WireError> result() { return std::move(error_); }
  bool failed() const { return error_.has_value(); }

  Check& text(const std::string& field, std::string_view value, std::size_t max, Text kind = Text::Line) {
    if (failed()) return *this;
    if (value.size() > max)
      return fail(field, "too long: " + std::to_string(value.size()) + " bytes, at most " + std::to_string(max));
    if (auto bad = firstInvalidUtf8(value)) return fail(field, describeInvalidUtf8(value, *bad));
    for (std::size_t i = 0; i < value.size(); ++i) {
      const auto c = static_cast<unsigned char>(value[i]);
      if (kind == Text::Free && (c == '\n' || c == '\t')) continue;
      if (c < 0x20 || c == 0x7f) return fail(field, "control character at byte " + std::to_string(i));
    }
    return *this;
  }
  Check& required(const std::string& field, std::string_view value, std::size_t max) {
    if (!failed() && value.empty()) return fail(field, "empty");
    return text(field, value, max);
  }
  Check& count(const std::string& field, std::size_t size, std::size_t max) {
    if (!failed() && size > max)
      return fail(field, "too many: " + std::to_string(size) + ", at most " + std::to_string(max));
    return *this;
  }
  Check& real(const std::string& field, double v, double lo, double hi) {
    if (failed()) return *this;
    if (!std::isfinite(v)) return fail(field, "not a finite number: " + number(v));
    if (v < lo || v > hi)
      return fail(field, "out of range: " + number(v) + " is not in [" + number(lo) + ", " + number(hi) + "]");
    return *this;
  }
  Check& integer(const std::string& field, std::int64_t v, std::int64_t lo, std::int64_t hi) {
    if (!failed() && (v < lo || v > hi))
      return fail(field, "out of range: " + std::to_string(v) + " is not in [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "]");
    return *this;
  }
  // 0 means "not given"; anything else must be a time the fleet takes.
  Check& time(const std::string& field, std::int64_t t) {
    if (!failed() && t != 0 && !isSaneTime(t))
      return fail(field, "out of range: " + formatIso8601(t) + " is not between " + formatIso8601(kEarliestTime) +
                             " and " + formatIso8601(kLatestTime));
    return *this;
  }
  template <typename E>
  Check& enumeration(const std::string& field, E value, E last) {
    const auto v = static_cast<std::int64_t>(value);
    if (!failed() && (v < 0 || v > static_cast<std::int64_t>(last)))
      return fail(field, "unknown value " + std::to_string(v) + " (0.." +
                             std::to_string(static_cast<std::int64_t>(last)) + ")");
    return *this;
  }
  Check& pose(const std::string& field, const msg::Pose2D& p) {
    return real(member(field, "x"), p.x(), -kMaxCoordinate, kMaxCoordinate)
        .real(member(field, "y"), p.y(), -kMaxCoordinate, kMaxCoordinate)
        .real(member(field, "theta"), p.theta(), -kMaxAngle, kMaxAngle);
  }
  Check& fail(const std::string& field, std::string reason) {
    if (!failed()) error_ = WireError{field, std::move(reason)};
    return *this;
  }

 private:
  std::optional<WireError> error_;
};

void checkTask(Check& c, const std::string& at, const msg::TaskDescriptor& t) {
  c.integer(member(at, "id"), t.id(), 0, INT64_MAX)
      .enumeration(member(at, "task_type"), t.task_type(), msg::TASK_MULTI_OBJECT_DELIVER)
      .text(member(at, "start_location"), t.start_location(), kMaxName)
      .text(member(at, "destination"), t.destination(), kMaxName)
      .time(member(at, "start_time_ms"), t.start_time_ms())
      .time(member(at, "end_time_ms"), t.end_time_ms())
      .text(member(at, "object_name"), t.object_name(), kMaxName)
      .text(member(at, "owner_name"), t.owner_name(), kMaxName)
      .text(member(at, "owner_email"), t.owner_email(), kMaxEmail)
      .text(member(at, "message"), t.message(), kMaxMessage, Check::Text::Free)
      .count(member(at, "stops"), t.stops().size(), kMaxStops);
  for (std::size_t i = 0; i < t.stops().size() && !c.failed(); ++i) {
    const auto& s = t.stops()[i];
    const std::string stop = item(member(at, "stops"), i);
    c.text(member(stop, "place"), s.place(), kMaxName)
        .enumeration(member(stop, "action"), s.action(), msg::STOP_DROPOFF)
        .text(member(stop, "object_name"), s.object_name(), kMaxName);
  }
  c.enumeration(member(at, "status"), t.status(), msg::STATUS_FAILED)
      .text(member(at, "robot_id"), t.robot_id(), kMaxRobotId)
      .time(member(at, "planned_start_ms"), t.planned_start_ms())
      .time(member(at, "planned_end_ms"), t.planned_end_ms());
}

// Request/reply correlation: a reply is routed by these, so they are checked first.
void checkCorrelation(Check& c, const std::string& client_id, const std::string& request_id) {
  c.text("client_id", client_id, kMaxClientId).text("request_id", request_id, kMaxRequestId);
}

// A request's correlation, the identity it asks the reply for (topics.h checks its form) and
// the token of whoever signed in.
template <typename Request>
void checkRequest(Check& c, const Request& s) {
  checkCorrelation(c, s.client_id(), s.request_id());
  c.text("reply_to", s.reply_to(), kMaxRobotId).text("token", s.token(), kMaxToken);
}

void checkReply(Check& c, msg::ReplyStatus status, const std::string& reason) {
  c.enumeration("status", status, msg::REPLY_ERROR).text("reason", reason, kMaxReason, Check::Text::Free);
}

template <std::size_t N>
std::string_view keyOf(const eprosima::fastrtps::fixed_string<N>& key) {
  return {key.c_str(), key.size()};
}
std::string_view keyOf(const std::string& id) { return id; }  // the per-robot types: no key

}  // namespace

std::optional<WireError> validate(const msg::BookingRequest& s) {
  Check c;
  checkRequest(c, s);
  c.enumeration("mode", s.mode(), msg::BOOK_AFTER_CURRENT).text("robot_id", s.robot_id(), kMaxRobotId);
  checkTask(c, "task", s.task());
  return c.result();
}

std::optional<WireError> validate(const msg::BookingReply& s) {
  Check c;
  checkCorrelation(c, s.client_id(), s.request_id());
  checkReply(c, s.status(), s.reason());
  c.text("field", s.field(), kMaxShort)
      .integer("task_id", s.task_id(), 0, INT64_MAX)
      .text("robot_id", s.robot_id(), kMaxRobotId)
      .time("planned_start_ms", s.planned_start_ms())
      .time("planned_end_ms", s.planned_end_ms())
      .time("earliest_fit_ms", s.earliest_fit_ms());
  return c.result();
}

std::optional<WireError> validate(const msg::CancelRequest& s) {
  Check c;
  checkRequest(c, s);
  c.integer("task_id", s.task_id(), 0, INT64_MAX)
      .text("robot_id", s.robot_id(), kMaxRobotId)
      .text("requester", s.requester(), kMaxName)
      .text("pin", s.pin(), kMaxShort);
  return c.result();
}

std::optional<WireError> validate(const msg::CancelReply& s) {
  Check c;
  checkCorrelation(c, s.client_id(), s.request_id());
  checkReply(c, s.status(), s.reason());
  c.text("field", s.field(), kMaxShort)
      .integer("task_id", s.task_id(), 0, INT64_MAX)
      .text("owner_name", s.owner_name(), kMaxName);
  return c.result();
}

std::optional<WireError> validate(const msg::QueryRequest& s) {
  Check c;
  checkRequest(c, s);
  c.enumeration("kind", s.kind(), msg::QUERY_USERS)
      .text("robot_filter", s.robot_filter(), kMaxRobotId)
      .text("status_filter", s.status_filter(), kMaxShort);
  return c.result();
}

std::optional<WireError> validate(const msg::QueryReply& s) {
  Check c;
  checkCorrelation(c, s.client_id(), s.request_id());
  checkReply(c, s.status(), s.reason());
  c.text("server_name", s.server_name(), kMaxName)
      .time("server_time_ms", s.server_time_ms())
      .count("tasks", s.tasks().size(), kMaxTasksPerReply)
      .count("users", s.users().size(), kMaxUsersPerReply);
  for (std::size_t i = 0; i < s.tasks().size() && !c.failed(); ++i) checkTask(c, item("tasks", i), s.tasks()[i]);
  for (std::size_t i = 0; i < s.users().size() && !c.failed(); ++i)
    c.text(member(item("users", i), "name"), s.users()[i].name(), kMaxName)
        .text(member(item("users", i), "email"), s.users()[i].email(), kMaxEmail);
  return c.result();
}

std::optional<WireError> validate(const msg::SessionRequest& s) {
  Check c;
  checkCorrelation(c, s.client_id(), s.request_id());
  c.text("reply_to", s.reply_to(), kMaxRobotId)
      .enumeration("op", s.op(), msg::SESSION_LOGOUT)
      .text("user", s.user(), kMaxName)
      .text("password", s.password(), kMaxPassword, Check::Text::Free)
      .text("token", s.token(), kMaxToken);
  return c.result();
}

std::optional<WireError> validate(const msg::SessionReply& s) {
  Check c;
  checkCorrelation(c, s.client_id(), s.request_id());
  checkReply(c, s.status(), s.reason());
  c.text("field", s.field(), kMaxShort)
      .text("token", s.token(), kMaxToken)
      .text("user", s.user(), kMaxName)
      .time("expires_ms", s.expires_ms());
  return c.result();
}

std::optional<WireError> validate(const msg::UserRequest& s) {
  Check c;
  checkRequest(c, s);
  c.enumeration("op", s.op(), msg::USER_PIN)
      .text("name", s.name(), kMaxName)
      .text("email", s.email(), kMaxEmail)
      .text("secret", s.secret(), kMaxPassword, Check::Text::Free);
  return c.result();
}

std::optional<WireError> validate(const msg::UserReply& s) {
  Check c;
  checkCorrelation(c, s.client_id(), s.request_id());
  checkReply(c, s.status(), s.reason());
  c.text("field", s.field(), kMaxShort);
  return c.result();
}

std::optional<WireError> validate(const msg::AuditRequest& s) {
  Check c;
  checkRequest(c, s);
  c.time("since_ms", s.since_ms());
  return c.result();
}

std::optional<WireError> validate(const msg::AuditReply& s) {
  Check c;
  checkCorrelation(c, s.client_id(), s.request_id());
  checkReply(c, s.status(), s.reason());
  c.count("entries", s.entries().size(), kMaxAuditPerReply);
  for (std::size_t i = 0; i < s.entries().size() && !c.failed(); ++i) {
    const auto& e = s.entries()[i];
    const std::string at = item("entries", i);
    c.integer(member(at, "seq"), e.seq(), 0, INT64_MAX)
        .time(member(at, "time_ms"), e.time_ms())
        .text(member(at, "kind"), e.kind(), kMaxShort)
        .text(member(at, "who"), e.who(), kMaxName)
        .text(member(at, "identity"), e.identity(), kMaxClientId)
        .text(member(at, "robot"), e.robot(), kMaxRobotId)
        .text(member(at, "detail"), e.detail(), kMaxReason, Check::Text::Free);
  }
  return c.result();
}

std::optional<WireError> validate(const msg::RobotSchedule& s) {
  Check c;
  c.required("robot_id", keyOf(s.robot_id()), kMaxRobotId)
      .integer("revision", s.revision(), 0, kMaxRevision)
      .time("computed_at_ms", s.computed_at_ms())
      .count("tasks", s.tasks().size(), kMaxTasksPerSchedule);
  for (std::size_t i = 0; i < s.tasks().size() && !c.failed(); ++i) {
    const auto& t = s.tasks()[i];
    checkTask(c, item("tasks", i), t);
    // What a robot executes was booked: it has an id and a window.
    c.integer(member(item("tasks", i), "id"), t.id(), 1, INT64_MAX);
    if (!c.failed() && (t.start_time_ms() == 0 || t.end_time_ms() == 0))
      c.fail(item("tasks", i), "a scheduled task has a window");
  }
  return c.result();
}

std::optional<WireError> validate(const msg::RobotStatus& s) {
  Check c;
  c.required("robot_id", keyOf(s.robot_id()), kMaxRobotId)
      .time("stamp_ms", s.stamp_ms())
      .pose("pose", s.pose())
      .real("pose_confidence", s.pose_confidence(), 0.0, 1.0)
      .enumeration("mode", s.mode(), msg::MODE_FAULT)
      .integer("current_task_id", s.current_task_id(), 0, INT64_MAX)
      .enumeration("current_task_type", s.current_task_type(), msg::TASK_MULTI_OBJECT_DELIVER)
      .text("current_action", s.current_action(), kMaxShort)
      .text("destination", s.destination(), kMaxName)
      .time("eta_ms", s.eta_ms())
      .count("objects_carried", s.objects_carried().size(), kMaxObjectsCarried)
      .integer("schedule_revision", s.schedule_revision(), 0, kMaxRevision);
  for (std::size_t i = 0; i < s.objects_carried().size() && !c.failed(); ++i)
    c.text(item("objects_carried", i), s.objects_carried()[i], kMaxName);
  return c.result();
}

std::optional<WireError> validate(const msg::TaskEvent& s) {
  Check c;
  c.required("robot_id", s.robot_id(), kMaxRobotId)
      .integer("task_id", s.task_id(), 1, INT64_MAX)
      .enumeration("kind", s.kind(), msg::EVENT_PREEMPTED)
      .integer("action_index", s.action_index(), 0, kMaxActionIndex)
      .text("action", s.action(), kMaxShort)
      .text("detail", s.detail(), kMaxReason, Check::Text::Free)
      .time("stamp_ms", s.stamp_ms());
  return c.result();
}

std::optional<WireError> validate(const msg::SetPoseRequest& s) {
  Check c;
  checkCorrelation(c, s.client_id(), s.request_id());
  c.required("robot_id", s.robot_id(), kMaxRobotId);
  return c.result();
}

std::optional<WireError> validate(const msg::SetPoseReply& s) {
  Check c;
  checkCorrelation(c, s.client_id(), s.request_id());
  c.text("robot_id", s.robot_id(), kMaxRobotId);
  checkReply(c, s.status(), s.reason());
  c.pose("pose", s.pose());
  return c.result();
}

std::optional<WireError> validate(const msg::DialogInput& s) {
  Check c;
  c.required("robot_id", keyOf(s.robot_id()), kMaxRobotId)
      .text("speaker_id", s.speaker_id(), kMaxSpeakerId)
      .time("stamp_ms", s.stamp_ms())
      .text("text", s.text(), kMaxSpeech, Check::Text::Free)
      .count("alternatives", s.alternatives().size(), kMaxAlternatives)
      .integer("utterance_id", s.utterance_id(), 0, std::numeric_limits<std::int64_t>::max());
  for (std::size_t i = 0; i < s.alternatives().size() && !c.failed(); ++i)
    c.text(member(item("alternatives", i), "text"), s.alternatives()[i].text(), kMaxSpeech, Check::Text::Free)
        .real(member(item("alternatives", i), "confidence"), s.alternatives()[i].confidence(), 0.0, 1.0);
  return c.result();
}

std::optional<WireError> validate(const msg::DialogOutput& s) {
  Check c;
  c.required("robot_id", keyOf(s.robot_id()), kMaxRobotId)
      .time("stamp_ms", s.stamp_ms())
      .text("text", s.text(), kMaxSpeech, Check::Text::Free)
      .text("dialog_state", s.dialog_state(), kMaxShort)
      .text("speaker_id", s.speaker_id(), kMaxSpeakerId)
      .integer("in_reply_to", s.in_reply_to(), 0, std::numeric_limits<std::int64_t>::max());
  return c.result();
}

std::optional<WireError> validate(const msg::SimClock& s) {
  Check c;
  c.time("sim_time_ms", s.sim_time_ms()).real("rate", s.rate(), 0.0, kMaxSimRate);
  return c.result();
}

std::optional<WireError> validate(const msg::LaserScan& s) {
  constexpr double kTurn = 2 * 3.14159265358979323846;
  Check c;
  c.required("robot_id", keyOf(s.robot_id()), kMaxRobotId)
      .time("stamp_ms", s.stamp_ms())
      .real("angle_min", s.angle_min(), -kTurn, kTurn)
      .real("angle_increment", s.angle_increment(), -kTurn, kTurn)
      .real("range_min", s.range_min(), 0.0, kMaxLaserRange)
      .real("range_max", s.range_max(), 0.0, kMaxLaserRange)
      .count("ranges", s.ranges().size(), kMaxScanBeams);
  if (!c.failed() && !(s.range_max() > s.range_min())) c.fail("range_max", "not above range_min");
  if (!c.failed() && s.ranges().size() > 1 && s.angle_increment() == 0.0f)
    c.fail("angle_increment", "zero for a scan of several beams");
  for (std::size_t i = 0; i < s.ranges().size() && !c.failed(); ++i) {
    // +inf is a beam with no return, as is any range beyond range_max (REP 117); NaN, -inf and
    // negative ranges mean nothing.
    const float r = s.ranges()[i];
    if (std::isnan(r) || r < 0.0f) c.fail(item("ranges", i), "not a range: " + number(r));
  }
  return c.result();
}

std::optional<WireError> validate(const msg::Odometry& s) {
  Check c;
  c.required("robot_id", keyOf(s.robot_id()), kMaxRobotId)
      .time("stamp_ms", s.stamp_ms())
      .pose("pose", s.pose())
      .real("vx", s.vx(), -kMaxSpeed, kMaxSpeed)
      .real("vy", s.vy(), -kMaxSpeed, kMaxSpeed)
      .real("omega", s.omega(), -kMaxSpeed, kMaxSpeed);
  return c.result();
}

std::optional<WireError> validate(const msg::VelocityCommand& s) {
  Check c;
  c.required("robot_id", keyOf(s.robot_id()), kMaxRobotId)
      .time("stamp_ms", s.stamp_ms())
      .real("vx", s.vx(), -kMaxSpeed, kMaxSpeed)
      .real("vy", s.vy(), -kMaxSpeed, kMaxSpeed)
      .real("omega", s.omega(), -kMaxSpeed, kMaxSpeed);
  return c.result();
}

std::optional<WireError> validate(const msg::PasserbyState& s) {
  Check c;
  c.required("person_id", keyOf(s.person_id()), kMaxRobotId)
      .time("stamp_ms", s.stamp_ms())
      .pose("pose", s.pose())
      .real("radius", s.radius(), 0.0, kMaxPersonRadius)
      .text("activity", s.activity(), kMaxShort);
  return c.result();
}

std::optional<WireError> validate(const msg::GroundTruthPose& s) {
  Check c;
  c.required("robot_id", keyOf(s.robot_id()), kMaxRobotId).time("stamp_ms", s.stamp_ms()).pose("pose", s.pose());
  return c.result();
}

void logRefusal(std::string_view topic, const WireError& error) {
  static log::Throttle throttle;
  std::uint64_t held = 0;
  if (throttle.admit(topic, held))
    log::warn("refused a sample on {}: {}{}", topic, error.message(), log::heldBack(held));
}

}  // namespace cobot::dds
