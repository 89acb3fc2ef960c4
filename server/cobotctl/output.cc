#include "server/cobotctl/output.h"

#include "common/task_json.h"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <numbers>
#include <optional>
#include <sstream>

namespace cobot::cobotctl {
namespace {

using nlohmann::json;

std::string time(TimeMs t) { return t == 0 ? std::string("-") : formatIso8601(t); }

json taskJson(const Task& t) { return cobot::taskJson(t, isoOrNull); }

std::string taskLine(const Task& t) {
  std::ostringstream out;
  out << std::setw(5) << t.id << "  " << std::left << std::setw(18) << toString(t.type) << std::setw(10)
      << toString(t.status) << std::setw(8) << (t.robot.empty() ? "-" : t.robot);
  if (t.type == TaskType::DeliverObject) out << t.start_location << " -> ";
  if (t.type == TaskType::MultiObjectDeliver)
    for (const auto& s : t.stops) out << toString(s.action) << "@" << s.place << " ";
  out << t.destination << "  owner " << t.owner_name << "  planned " << time(t.planned_start) << " .. "
      << time(t.planned_end) << "\n";
  return out.str();
}

// The offer of an infeasible answer, for people (booking replies and `cobotctl solve` alike).
std::string offerLine(std::optional<TimeMs> earliest, bool proven, const std::string& none) {
  if (earliest)
    return "earliest time it would fit: " + formatIso8601(*earliest) +
           (proven ? " (same window length; no earlier candidate start fits)\n"
                   : " (same window length; the earliest found, an earlier start may fit)\n");
  return none.empty() ? std::string() : "no time offered: " + none + "\n";
}

// `cobotctl solve` without --json.
std::string solveText(const nlohmann::json& result) {
  std::ostringstream out;
  const std::string status = result.value("status", "invalid");
  if (status == "solved") {
    out << "solved by " << result.value("solver", "") << ", objective " << result.value("objective", 0.0)
        << (result.value("proven_optimal", false) ? " (proven optimal)" : "") << "\n";
    for (const auto& robot : result["robots"]) {
      out << robot.value("id", "") << ":";
      if (robot["tasks"].empty()) out << " no tasks";
      out << "\n";
      for (const auto& t : robot["tasks"])
        out << "  task " << t["id"].get<TaskId>() << "  " << formatIso8601(t["start"].get<TimeMs>()) << " .. "
            << formatIso8601(t["end"].get<TimeMs>()) << "\n";
    }
    return out.str();
  }
  out << "infeasible" << (result.value("proven", false) ? " (proven)" : " (no schedule found within the budget)")
      << ": " << result.value("reason", "") << "\n";
  const auto& earliest = result["earliest_start"];
  out << offerLine(earliest.is_null() ? std::nullopt : std::optional<TimeMs>(earliest.get<TimeMs>()),
                   result.value("earliest_proven", false),
                   result["no_offer"].is_null() ? std::string() : result["no_offer"].get<std::string>());
  return out.str();
}

}  // namespace

std::string formatPlaces(const Map& map, bool as_json) {
  if (as_json) {
    json list = json::array();
    for (const auto& p : map.places())
      list.push_back({{"id", p.id},
                      {"name", p.name},
                      {"kind", toString(p.kind)},
                      {"aliases", p.aliases},
                      {"occupant", p.occupant},
                      {"pose", {{"x", p.pose.x}, {"y", p.pose.y}, {"theta", p.pose.theta}}}});
    return json{{"map", map.name()}, {"places", list}}.dump(2) + "\n";
  }
  std::ostringstream out;
  out << map.places().size() << " places on map '" << map.name() << "'\n";
  for (const auto& p : map.places()) {
    out << "  " << std::left << std::setw(10) << p.id << std::setw(14) << toString(p.kind) << p.name;
    if (!p.occupant.empty()) out << " (" << p.occupant << ")";
    if (!p.aliases.empty()) {
      out << "  aka";
      for (const auto& a : p.aliases) out << " '" << a << "'";
    }
    out << "\n";
  }
  return out.str();
}

std::string formatBookingReply(const BookingReply& r, bool as_json) {
  if (as_json) {
    json j{{"status", toString(r.status)}, {"request_id", r.request_id}};
    if (r.status == ReplyStatus::Success) {
      j["task_id"] = r.task_id;
      j["robot"] = r.robot;
      j["planned_start"] = formatIso8601(r.planned_start);
      j["planned_end"] = formatIso8601(r.planned_end);
    } else {
      j["reason"] = r.reason;
      if (!r.field.empty()) j["field"] = r.field;
      if (r.earliest_fit) {
        j["earliest_fit"] = formatIso8601(r.earliest_fit);
        j["earliest_fit_proven"] = r.earliest_fit_proven;
      }
      if (!r.no_fit_reason.empty()) j["no_fit_reason"] = r.no_fit_reason;
    }
    return j.dump(2) + "\n";
  }
  if (r.status == ReplyStatus::Success)
    return "booked task " + std::to_string(r.task_id) + " on " + r.robot + ", planned " + time(r.planned_start) +
           " .. " + time(r.planned_end) + "\n";
  std::string out = std::string(toString(r.status)) + ": " + (r.field.empty() ? "" : r.field + ": ") + r.reason + "\n";
  out += offerLine(r.earliest_fit ? std::optional<TimeMs>(r.earliest_fit) : std::nullopt, r.earliest_fit_proven,
                   r.no_fit_reason);
  return out;
}

std::string formatCancelReply(const CancelReply& r, bool as_json) {
  if (as_json)
    return json{{"status", toString(r.status)},
                {"task_id", r.task_id},
                {"owner", r.owner_name},
                {"reason", r.reason},
                {"field", r.field}}
               .dump(2) +
           "\n";
  if (r.status == ReplyStatus::Success)
    return "cancelled task " + std::to_string(r.task_id) + "; its owner " + r.owner_name + " is notified\n";
  return std::string(toString(r.status)) + ": " + r.reason + "\n";
}

std::string formatTasks(const std::vector<Task>& tasks, bool as_json) {
  if (as_json) {
    json list = json::array();
    for (const auto& t : tasks) list.push_back(taskJson(t));
    return list.dump(2) + "\n";
  }
  if (tasks.empty()) return "no tasks\n";
  std::string out;
  for (const auto& t : tasks) out += taskLine(t);
  return out;
}

std::string formatUsers(const std::vector<UserInfo>& users, bool as_json) {
  if (as_json) {
    json list = json::array();
    for (const auto& u : users)
      list.push_back({{"name", u.name}, {"email", u.email}, {"administrator", u.administrator}});
    return list.dump(2) + "\n";
  }
  std::ostringstream out;
  for (const auto& u : users)
    out << std::left << std::setw(20) << u.name << std::setw(30) << u.email
        << (u.administrator ? "administrator" : "user") << "\n";
  return out.str();
}

std::string formatAudit(const std::vector<AuditEntry>& entries, bool as_json) {
  if (as_json) {
    json list = json::array();
    for (const auto& e : entries)
      list.push_back({{"seq", e.seq},
                      {"time", formatIso8601(e.time)},
                      {"kind", e.kind},
                      {"who", e.who},
                      {"identity", e.identity},
                      {"robot", e.robot},
                      {"detail", e.detail}});
    return list.dump(2) + "\n";
  }
  if (entries.empty()) return "no audit entries\n";
  std::string out;
  for (const auto& e : entries)
    out += formatIso8601(e.time) + "  " + e.kind + "  " + (e.who.empty() ? "-" : e.who) + "  from " + e.identity +
           (e.robot.empty() ? "" : " via " + e.robot) + ": " + e.detail + "\n";
  return out;
}

std::string formatSchedules(const std::vector<RobotSchedule>& schedules, bool as_json) {
  if (as_json) {
    json list = json::array();
    for (const auto& s : schedules) {
      json tasks = json::array();
      for (const auto& t : s.tasks) tasks.push_back(taskJson(t));
      list.push_back({{"robot", s.robot},
                      {"revision", s.revision},
                      {"computed_at", formatIso8601(s.computed_at)},
                      {"tasks", tasks}});
    }
    return list.dump(2) + "\n";
  }
  std::string out;
  for (const auto& s : schedules) {
    out += s.robot + " (revision " + std::to_string(s.revision) + ", " + std::to_string(s.tasks.size()) + " tasks)\n";
    for (const auto& t : s.tasks) out += "  " + taskLine(t);
  }
  return out;
}

std::string formatSetPoseReply(const SetPoseReply& r, const Pose2& told, bool as_json) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const auto pose = [&](const Pose2& p) { return json{{"x", p.x}, {"y", p.y}, {"theta_deg", p.theta * kDeg}}; };
  if (as_json) {
    json j{{"robot", r.robot}, {"status", toString(r.status)}, {"told", pose(told)}, {"reason", r.reason}};
    if (r.status == ReplyStatus::Success) j["pose"] = pose(r.pose);
    return j.dump(2) + "\n";
  }
  if (r.status != ReplyStatus::Success) return std::string(toString(r.status)) + ": " + r.reason + "\n";
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << r.robot << " localizes again from (" << r.pose.x << ", " << r.pose.y
      << ", " << std::setprecision(1) << r.pose.theta * kDeg << " deg)\n";
  return out.str();
}

std::string formatStatuses(const std::vector<RobotStatus>& statuses, bool as_json) {
  if (as_json) {
    json list = json::array();
    for (const auto& s : statuses)
      list.push_back({{"robot", s.robot},
                      {"stamp", formatIso8601(s.stamp)},
                      {"mode", toString(s.mode)},
                      {"pose", {{"x", s.pose.x}, {"y", s.pose.y}, {"theta", s.pose.theta}}},
                      {"confidence", s.pose_confidence},
                      {"task", s.current_task},
                      {"task_type", toString(s.current_task_type)},
                      {"action", s.current_action},
                      {"destination", s.destination},
                      {"eta", s.eta ? json(formatIso8601(s.eta)) : json(nullptr)},
                      {"carrying", s.objects_carried},
                      {"schedule_revision", s.schedule_revision}});
    return list.dump(2) + "\n";
  }
  std::ostringstream out;
  for (const auto& s : statuses) {
    out << std::left << std::setw(8) << s.robot << std::setw(11) << toString(s.mode) << std::fixed
        << std::setprecision(2) << "(" << s.pose.x << ", " << s.pose.y << ")  ";
    if (s.current_task)
      out << "task " << s.current_task << " " << toString(s.current_task_type) << " " << s.current_action << " -> "
          << s.destination << " eta " << time(s.eta);
    else
      out << "free";
    if (!s.objects_carried.empty()) {
      out << "  carrying";
      for (const auto& o : s.objects_carried) out << " " << o;
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace cobot::cobotctl

#include "server/scheduling/problem_json.h"

namespace cobot::cobotctl {

int solveProblemText(const std::string& text, std::ostream& out, std::ostream& err, bool as_json) {
  const nlohmann::json result = scheduling::solveProblemFile(text);
  const std::string status = result.value("status", "invalid");
  if (as_json || status == "invalid") {
    out << result.dump(2) << "\n";
  } else {
    out << solveText(result);
  }
  if (status == "solved") return kExitSuccess;
  if (status == "infeasible") return kExitInfeasible;
  err << "cobotctl: invalid problem file: " << result.value("field", std::string()) << ": "
      << result.value("reason", std::string()) << "\n";
  return kExitInvalid;
}

}  // namespace cobot::cobotctl
