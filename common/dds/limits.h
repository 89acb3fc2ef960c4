// The sizes and ranges a sample on the fleet's topics may have (idl/Common.idl names this
// header). fastddsgen 2.3 enforces neither string nor sequence bounds (../shared/FASTDDS.md), so
// every reader checks each sample against these before anything is used (validate.h). They are
// the hard caps of what a process takes in; the cores keep tighter or equal policies of their
// own (TaskLimits: 128-byte names, 1000-byte messages, 12 stops), which then name the field.
// Plain constants: cores may read them without seeing DDS.
#pragma once

#include <cstddef>

namespace cobot::dds::limits {

// Texts, in bytes of strict UTF-8.
inline constexpr std::size_t kMaxRobotId = 64;     // = kMaxKeyLength (common/dds/convert.h)
inline constexpr std::size_t kMaxClientId = 256;   // prefix, host name, pid and a counter (makeClientId)
inline constexpr std::size_t kMaxRequestId = 320;  // the client id and a counter
inline constexpr std::size_t kMaxSpeakerId = 128;  // who speaks to a robot
inline constexpr std::size_t kMaxName = 128;       // places, owners, objects, users, the server's name
inline constexpr std::size_t kMaxEmail = 254;      // RFC 5321's limit of a path
inline constexpr std::size_t kMaxMessage = 1000;   // a DeliverMessage text
inline constexpr std::size_t kMaxSpeech = 4000;    // what a person or the robot says in one sample
inline constexpr std::size_t kMaxReason = 8192;    // reasons in replies, details of task events
inline constexpr std::size_t kMaxToken = 128;      // a session token (common/accounts.h: 86 characters)
inline constexpr std::size_t kMaxPassword = 1024;  // a password or PIN in a sign-in or user request
inline constexpr std::size_t kMaxShort = 64;       // action names, dialog states, fields, filters, activities

// Sequences, in elements.
inline constexpr std::size_t kMaxStops = 12;  // of a MultiObjectDeliver
inline constexpr std::size_t kMaxObjectsCarried = 12;
inline constexpr std::size_t kMaxScanBeams = 4096;        // ranges of one laser scan
inline constexpr std::size_t kMaxTasksPerSchedule = 500;  // one robot's schedule
inline constexpr std::size_t kMaxTasksPerReply = 10'000;  // a QUERY_TASKS reply (the server sends the newest)
inline constexpr std::size_t kMaxUsersPerReply = 10'000;
inline constexpr std::size_t kMaxAuditPerReply = 1'000;
inline constexpr std::size_t kMaxAlternatives = 10;  // n-best speech hypotheses

// Numbers. Every double must be finite besides; times are 0 (not given) or within the fleet's
// sane range (common/time.h: years 2000 to 2200).
inline constexpr double kMaxCoordinate = 1e5;     // metres from a frame's origin (poses, odometry)
inline constexpr double kMaxAngle = 1e3;          // radians (angles are normalized after)
inline constexpr double kMaxSpeed = 10.0;         // m/s and rad/s (odometry, velocity commands)
inline constexpr double kMaxLaserRange = 1000.0;  // metres; a range beyond range_max (+inf too) is no return
inline constexpr double kMaxPersonRadius = 10.0;  // metres
inline constexpr double kMaxSimRate = 10'000.0;   // sim seconds per wall second
inline constexpr int kMaxActionIndex = 10'000;
// Schedule revisions: the server's start at its start time in ms and rise by one per change.
inline constexpr long long kMaxRevision = 1'000'000'000'000'000;

}  // namespace cobot::dds::limits
