// Names of the endpoint QoS profiles in deploy/dds/profiles.xml (the one file of QoS profiles).
#pragma once

namespace cobot::dds::qos {

inline constexpr const char* kRequest = "request";  // reliable keep-all: requests, dialog
inline constexpr const char* kReply = "reply";      // reliable transient-local keep-last 64: one client's replies
// Task events: reliable, transient-local, keep-last 64 per writer: each robot's writer keeps its
// recent events, so a server that (re)starts hears what happened while it was away.
inline constexpr const char* kEvents = "events";
inline constexpr const char* kSchedule = "schedule";  // reliable transient-local keep-last 1 per robot
inline constexpr const char* kStatus = "status";      // reliable keep-last 1 per robot, liveliness 1 s
inline constexpr const char* kStream = "stream";      // sensor and command streams, newest wins
inline constexpr const char* kClock = "clock";        // the fleet clock, transient-local

}  // namespace cobot::dds::qos
