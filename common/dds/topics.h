// The one home of the fleet's DDS topic names.
//
// A topic says who may write it, so that DDS Security's permissions (deploy/cobot-keys) can
// enforce it and every reader knows whose sample it holds:
//   cobot/<kind>/request           people's requests to the server (each carries its sender's token)
//   cobot/<kind>/request/<robot>   a robot's own requests (its dialog books and cancels for passers-by)
//   cobot/<kind>/reply/<identity>  the server's replies to one client identity: nobody else reads them
//   cobot/robot/<robot>/<leaf>     one robot's topics: its schedule (written by the server only), its
//                                  status, events, words and velocity commands (by the robot only),
//                                  its sensors (by the simulator or its drivers), words to it, set-pose
//   cobot/sim/...                  the simulator's own: the fleet clock, passers-by, ground truth
// Kinds, leaves and identities never contain '/'; ids are checked by validTopicPart().
#pragma once

#include <string>
#include <string_view>

namespace cobot::dds::topics {

// Request/reply kinds.
inline constexpr const char* kBooking = "booking";
inline constexpr const char* kCancel = "cancel";
inline constexpr const char* kQuery = "query";
inline constexpr const char* kSession = "session";  // sign-in and sign-out (Accounts.idl)
inline constexpr const char* kUsers = "users";
inline constexpr const char* kAudit = "audit";

inline std::string request(std::string_view kind) { return "cobot/" + std::string(kind) + "/request"; }
inline std::string robotRequest(std::string_view kind, std::string_view robot) {
  return request(kind) + "/" + std::string(robot);
}
inline std::string reply(std::string_view kind, std::string_view identity) {
  return "cobot/" + std::string(kind) + "/reply/" + std::string(identity);
}

// The leaves of a robot's topics.
inline constexpr const char* kSchedule = "schedule";
inline constexpr const char* kStatus = "status";
inline constexpr const char* kTaskEvent = "event";
inline constexpr const char* kDialogInput = "dialog_in";
inline constexpr const char* kDialogOutput = "dialog_out";
inline constexpr const char* kLaserScan = "scan";
inline constexpr const char* kOdometry = "odometry";
inline constexpr const char* kVelocityCommand = "cmd_vel";
inline constexpr const char* kSetPoseRequest = "set_pose_request";
inline constexpr const char* kSetPoseReply = "set_pose_reply";

inline std::string robot(std::string_view robot, std::string_view leaf) {
  return "cobot/robot/" + std::string(robot) + "/" + std::string(leaf);
}

inline constexpr const char* kSimClock = "cobot/sim/clock";
inline constexpr const char* kPasserby = "cobot/sim/passerby";
inline constexpr const char* kGroundTruth = "cobot/sim/ground_truth";

// A robot id or client identity that may be part of a topic name (and of a permissions
// grant): 1-64 of letters, digits, '_', '.', '-', starting with a letter or digit.
inline bool validTopicPart(std::string_view part) {
  if (part.empty() || part.size() > 64 || part.front() == '.' || part.front() == '-' || part.front() == '_')
    return false;
  for (char c : part) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

}  // namespace cobot::dds::topics
