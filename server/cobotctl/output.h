// How cobotctl prints what it gets: text for people, JSON (--json) for scripts. Pure functions
// of core types, so they are tested without DDS.
#pragma once

#include "common/accounts.h"
#include "common/booking.h"
#include "common/fleet.h"
#include "common/map.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace cobot::cobotctl {

std::string formatPlaces(const Map& map, bool json);
std::string formatBookingReply(const BookingReply& reply, bool json);
std::string formatCancelReply(const CancelReply& reply, bool json);
std::string formatTasks(const std::vector<Task>& tasks, bool json);
std::string formatUsers(const std::vector<UserInfo>& users, bool json);
// `cobotctl audit`: one line per entry (time, kind, who, identity, robot, detail).
std::string formatAudit(const std::vector<AuditEntry>& entries, bool json);
std::string formatSchedules(const std::vector<RobotSchedule>& schedules, bool json);
std::string formatStatuses(const std::vector<RobotStatus>& statuses, bool json);
// `cobotctl pose`: the robot's answer, with the pose it was told.
std::string formatSetPoseReply(const SetPoseReply& reply, const Pose2& told, bool json);

// `cobotctl solve`: solves a problem file's text and prints the result on `out`, as JSON (the
// format of server/scheduling/README.md) or as text: each robot's tasks, or why it is infeasible
// and the offer; returns the exit code (0 solved, 3 infeasible, 2 invalid file, naming the
// problem on `err`).
int solveProblemText(const std::string& text, std::ostream& out, std::ostream& err, bool json);

}  // namespace cobot::cobotctl
