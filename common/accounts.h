// Accounts on the wire, as core types: signing in and out (a token that every booking, cancel,
// query and user change carries), managing users (administrators; a user their own password
// and PIN) and reading the audit log (administrators). The limits every string from the wire
// is checked against, and the token's fixed form, live here too.
#pragma once

#include "common/booking.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cobot {

inline constexpr std::size_t kMaxUserName = 64;    // bytes of UTF-8
inline constexpr std::size_t kMaxPassword = 1024;  // bytes
inline constexpr std::size_t kMinPassword = 8;
inline constexpr std::size_t kMinPin = 4;  // digits
inline constexpr std::size_t kMaxPin = 12;
// "cbt1_" + 16 hex digits (the selector, the public half) + "_" + 64 hex digits (the secret).
inline constexpr std::string_view kTokenPrefix = "cbt1_";
inline constexpr std::size_t kTokenSelectorLength = 16;
inline constexpr std::size_t kTokenSecretLength = 64;
inline constexpr std::size_t kTokenLength = 5 + kTokenSelectorLength + 1 + kTokenSecretLength;
// Audit entries one reply carries at most; `more` says when there were more.
inline constexpr std::size_t kMaxAuditEntries = 1000;

// Problems with a field of an account request, by the field's wire name; nullopt when it is fine.
std::optional<FieldError> checkUserName(std::string_view field, std::string_view name);
std::optional<FieldError> checkPassword(std::string_view field, std::string_view password);
std::optional<FieldError> checkPin(std::string_view field, std::string_view pin);
// The fixed form of a token (not whether it is valid): exactly kTokenLength characters.
std::optional<FieldError> checkTokenForm(std::string_view field, std::string_view token);

enum class SessionOp { Login, Logout };

struct SessionRequest {
  std::string client_id;
  std::string request_id;
  SessionOp op = SessionOp::Login;
  std::string user;      // Login
  std::string password;  // Login
  std::string token;     // Logout: the token to revoke
  // Set by the DDS adapter only, from the channel the request came in on; never from the wire.
  std::string identity;
  std::string via_robot;
  bool operator==(const SessionRequest&) const = default;
};

struct SessionReply {
  std::string client_id;
  std::string request_id;
  ReplyStatus status = ReplyStatus::Error;
  std::string reason;
  std::string field;  // Invalid: the offending field
  std::string token;  // Login: the new token
  std::string user;   // the account's name as stored
  bool administrator = false;
  TimeMs expires = 0;
  bool operator==(const SessionReply&) const = default;
};

enum class UserOp { Add, Remove, Password, Role, Pin };
std::string_view toString(UserOp op);  // "add", "remove", "passwd", "role", "pin"

struct UserRequest {
  std::string client_id;
  std::string request_id;
  std::string token;
  UserOp op = UserOp::Add;
  std::string name;            // the account; empty for Password / Pin: the signed-in user's own
  std::string email;           // Add
  bool administrator = false;  // Add, Role
  std::string secret;          // Add, Password: the password; Pin: the PIN (empty: remove it)
  std::string identity;        // adapter only, as in SessionRequest
  std::string via_robot;       // adapter only
  bool operator==(const UserRequest&) const = default;
};

struct UserReply {
  std::string client_id;
  std::string request_id;
  ReplyStatus status = ReplyStatus::Error;
  std::string reason;
  std::string field;
  bool operator==(const UserReply&) const = default;
};

// One line of the audit log: a cancel, a refused request, a sign-in (failed or not), a user
// change, a refused forgery.
struct AuditEntry {
  std::int64_t seq = 0;
  TimeMs time = 0;
  std::string kind;      // "cancel", "refused", "login", "login-failed", "user-add", "forgery", ...
  std::string who;       // the signed-in user; via a robot the name said to it; a failed login the name tried
  std::string identity;  // who sent it on the bus (today the client id; with DDS Security its identity)
  std::string robot;     // the robot a dialog request came through, empty otherwise
  std::string detail;    // what was asked, and why it was refused
  bool operator==(const AuditEntry&) const = default;
};

struct AuditRequest {
  std::string client_id;
  std::string request_id;
  std::string token;
  TimeMs since = 0;       // entries at or after this time
  std::string identity;   // adapter only
  std::string via_robot;  // adapter only
  bool operator==(const AuditRequest&) const = default;
};

struct AuditReply {
  std::string client_id;
  std::string request_id;
  ReplyStatus status = ReplyStatus::Error;
  std::string reason;
  std::vector<AuditEntry> entries;  // oldest first, at most kMaxAuditEntries
  bool more = false;                // there were more entries since `since`
  bool operator==(const AuditReply&) const = default;
};

}  // namespace cobot
