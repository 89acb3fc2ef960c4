// Booking, cancel and query exchanges between clients and the scheduling server, as core types:
// the request modes of the paper's Algorithms 1 and 2, the reply statuses, and the one mapping
// of statuses to command-line exit codes.
//
// Every request carries the token of a signed-in user (common/accounts.h), except those that a
// robot's dialog makes for a passer-by: those come through the robot. Two fields say where a
// request came from; the DDS adapter sets them from the channel it arrived on and they are
// never read from the wire (convert() leaves them empty): `identity`, who sent it on the bus,
// and `via_robot`, the robot whose dialog made it (empty for everyone else).
#pragma once

#include "common/task.h"

#include <string>
#include <string_view>
#include <vector>

namespace cobot {

enum class BookingMode {
  Window,        // any robot, inside the task's window
  Now,           // NEW_TASK_NOW: on `robot`, now, at the front of its schedule
  AfterCurrent,  // NEW_TASK_LATER: on `robot`, when its current task ends
};

enum class ReplyStatus { Success, Invalid, Infeasible, Unauthorized, NotFound, Error };

std::string_view toString(BookingMode mode);
std::string_view toString(ReplyStatus status);

// Exit codes of every command-line verb: 0 success, 2 invalid input, 3 infeasible,
// 4 no server, 5 unauthorized, 6 not found, 1 anything else.
enum ExitCode : int {
  kExitSuccess = 0,
  kExitError = 1,
  kExitInvalid = 2,
  kExitInfeasible = 3,
  kExitNoServer = 4,
  kExitUnauthorized = 5,
  kExitNotFound = 6,
};
int exitCodeFor(ReplyStatus status);

struct BookingRequest {
  std::string client_id;
  std::string request_id;
  std::string token;
  BookingMode mode = BookingMode::Window;
  std::string robot;      // Now / AfterCurrent: the robot that was interrupted
  Task task;              // owner: the signed-in user's name, or another's (administrators only)
  std::string identity;   // adapter only
  std::string via_robot;  // adapter only
  bool operator==(const BookingRequest&) const = default;
};

struct BookingReply {
  std::string client_id;
  std::string request_id;
  ReplyStatus status = ReplyStatus::Error;
  std::string reason;
  std::string field;  // Invalid: the offending field
  TaskId task_id = 0;
  std::string robot;
  TimeMs planned_start = 0;
  TimeMs planned_end = 0;
  // Infeasible: a later window start (same length) at which the booking fits, checked by the
  // scheduler, 0 if none is offered; for a NEW_TASK_NOW booking, when the robot could start it
  // after its current task.
  TimeMs earliest_fit = 0;
  bool earliest_fit_proven = false;  // earliest_fit is the earliest the scheduler's candidates hold
  std::string no_fit_reason;         // Infeasible without an offer: why none is made
  bool operator==(const BookingReply&) const = default;
};

struct CancelRequest {
  std::string client_id;
  std::string request_id;
  std::string token;
  TaskId task_id = 0;  // 0: the current task of `robot`
  std::string robot;
  // Via a robot only (a signed-in user's cancel is decided on the account): the name the
  // passer-by gave, and the PIN they said (the server's dialog policy decides what counts).
  std::string requester;
  std::string pin;
  std::string identity;   // adapter only
  std::string via_robot;  // adapter only
  bool operator==(const CancelRequest&) const = default;
};

struct CancelReply {
  std::string client_id;
  std::string request_id;
  ReplyStatus status = ReplyStatus::Error;
  std::string reason;
  std::string field;  // Unauthorized: "pin" when the dialog must ask the passer-by for a PIN
  TaskId task_id = 0;
  std::string owner_name;
  bool operator==(const CancelReply&) const = default;
};

enum class QueryKind { Ping, Tasks, Users };

struct QueryRequest {
  std::string client_id;
  std::string request_id;
  std::string token;  // Tasks and Users; a Ping needs none
  QueryKind kind = QueryKind::Ping;
  std::string robot_filter;
  std::string status_filter;
  std::string identity;   // adapter only
  std::string via_robot;  // adapter only
  bool operator==(const QueryRequest&) const = default;
};

struct UserInfo {
  std::string name;
  std::string email;
  bool administrator = false;
  bool operator==(const UserInfo&) const = default;
};

struct QueryReply {
  std::string client_id;
  std::string request_id;
  ReplyStatus status = ReplyStatus::Error;
  std::string reason;
  std::string server_name;
  TimeMs server_time = 0;
  std::vector<Task> tasks;
  std::vector<UserInfo> users;
  std::vector<std::string> robots;  // every reply: the fleet's robot ids (each has its own topics)
  bool operator==(const QueryReply&) const = default;
};

}  // namespace cobot
