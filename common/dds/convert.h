// Free convert() functions between the wire types (idl/) and the core types (common/), one
// pair per type, each round-trip tested. Keys the wire bounds (robot ids: @key string<64>) are
// checked here: an over-long key throws DdsError instead of being silently truncated.
#pragma once

#include "common/accounts.h"
#include "common/booking.h"
#include "common/dds/types.h"
#include "common/fleet.h"

#include <string>

namespace cobot::dds {

inline constexpr std::size_t kMaxKeyLength = 64;

// A robot's or a person's id into a wire sample (a key of the shared topics, a plain string on a
// robot's own): throws DdsError when it is longer than kMaxKeyLength, never truncates.
void checkIdLength(const std::string& id, std::size_t limit);
inline void setId(std::string& out, const std::string& id) {
  checkIdLength(id, kMaxKeyLength);
  out = id;
}
template <std::size_t N>
void setId(eprosima::fastrtps::fixed_string<N>& out, const std::string& id) {
  checkIdLength(id, N);
  out = id;
}

void convert(const Task& in, msg::TaskDescriptor& out);
void convert(const msg::TaskDescriptor& in, Task& out);

void convert(const BookingRequest& in, msg::BookingRequest& out);
void convert(const msg::BookingRequest& in, BookingRequest& out);
void convert(const BookingReply& in, msg::BookingReply& out);
void convert(const msg::BookingReply& in, BookingReply& out);

void convert(const CancelRequest& in, msg::CancelRequest& out);
void convert(const msg::CancelRequest& in, CancelRequest& out);
void convert(const CancelReply& in, msg::CancelReply& out);
void convert(const msg::CancelReply& in, CancelReply& out);

void convert(const QueryRequest& in, msg::QueryRequest& out);
void convert(const msg::QueryRequest& in, QueryRequest& out);
void convert(const QueryReply& in, msg::QueryReply& out);
void convert(const msg::QueryReply& in, QueryReply& out);

// Accounts (convert_accounts.cc).
void convert(const SessionRequest& in, msg::SessionRequest& out);
void convert(const msg::SessionRequest& in, SessionRequest& out);
void convert(const SessionReply& in, msg::SessionReply& out);
void convert(const msg::SessionReply& in, SessionReply& out);
void convert(const UserRequest& in, msg::UserRequest& out);
void convert(const msg::UserRequest& in, UserRequest& out);
void convert(const UserReply& in, msg::UserReply& out);
void convert(const msg::UserReply& in, UserReply& out);
void convert(const AuditRequest& in, msg::AuditRequest& out);
void convert(const msg::AuditRequest& in, AuditRequest& out);
void convert(const AuditReply& in, msg::AuditReply& out);
void convert(const msg::AuditReply& in, AuditReply& out);

void convert(const RobotSchedule& in, msg::RobotSchedule& out);
void convert(const msg::RobotSchedule& in, RobotSchedule& out);
void convert(const RobotStatus& in, msg::RobotStatus& out);
void convert(const msg::RobotStatus& in, RobotStatus& out);
void convert(const TaskEvent& in, msg::TaskEvent& out);
void convert(const msg::TaskEvent& in, TaskEvent& out);
void convert(const SetPoseRequest& in, msg::SetPoseRequest& out);
void convert(const msg::SetPoseRequest& in, SetPoseRequest& out);
void convert(const SetPoseReply& in, msg::SetPoseReply& out);
void convert(const msg::SetPoseReply& in, SetPoseReply& out);

void convert(const Pose2& in, msg::Pose2D& out);
void convert(const msg::Pose2D& in, Pose2& out);

// The wire value of a core value, for one-line use: `writer.write(toWire<msg::RobotStatus>(s))`.
template <typename Wire, typename Core>
Wire toWire(const Core& core) {
  Wire wire;
  convert(core, wire);
  return wire;
}
template <typename Core, typename Wire>
Core fromWire(const Wire& wire) {
  Core core;
  convert(wire, core);
  return core;
}

}  // namespace cobot::dds
