// The one home of the fleet's DDS topic names.
#pragma once

namespace cobot::dds::topics {

inline constexpr const char* kBookingRequest = "cobot/booking/request";
inline constexpr const char* kBookingReply = "cobot/booking/reply";
inline constexpr const char* kCancelRequest = "cobot/cancel/request";
inline constexpr const char* kCancelReply = "cobot/cancel/reply";
inline constexpr const char* kQueryRequest = "cobot/query/request";
inline constexpr const char* kQueryReply = "cobot/query/reply";
inline constexpr const char* kSessionRequest = "cobot/session/request";  // login, logout
inline constexpr const char* kSessionReply = "cobot/session/reply";
inline constexpr const char* kUsersRequest = "cobot/users/request";
inline constexpr const char* kUsersReply = "cobot/users/reply";
inline constexpr const char* kAuditRequest = "cobot/audit/request";
inline constexpr const char* kAuditReply = "cobot/audit/reply";

inline constexpr const char* kRobotSchedule = "cobot/fleet/schedule";
inline constexpr const char* kRobotStatus = "cobot/fleet/status";
inline constexpr const char* kTaskEvent = "cobot/fleet/task_event";
inline constexpr const char* kSetPoseRequest = "cobot/fleet/set_pose/request";
inline constexpr const char* kSetPoseReply = "cobot/fleet/set_pose/reply";

inline constexpr const char* kDialogInput = "cobot/dialog/input";
inline constexpr const char* kDialogOutput = "cobot/dialog/output";

inline constexpr const char* kSimClock = "cobot/sim/clock";
inline constexpr const char* kLaserScan = "cobot/robot/scan";
inline constexpr const char* kOdometry = "cobot/robot/odometry";
inline constexpr const char* kVelocityCommand = "cobot/robot/cmd_vel";
inline constexpr const char* kPasserby = "cobot/sim/passerby";
inline constexpr const char* kGroundTruth = "cobot/sim/ground_truth";

}  // namespace cobot::dds::topics
