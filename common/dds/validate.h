// The boundary check of every sample a process reads: one validate() per wire type, which
// returns the first problem (the field, "task.stops[3].place", and why, "too long: 300 bytes, at
// most 128") or nothing. It checks what the wire cannot (limits.h): every string's size and that
// it is strict UTF-8 (common/utf8.h) without control characters (free texts may hold newlines
// and tabs), every sequence's size, every double finite and in range, every enum one of its
// values, every time 0 or within the sane range. What a value means (a known place, a window
// after now, an operator's pose on the map) is the core's to judge, which names the problem in
// its reply; SetPoseRequest's pose and sigmas are left to the robot (checkGivenPose) for that.
//
// Reader<T> (node.h) calls admit() on each sample before its callback: a refused sample is not
// delivered, counted per reader, and logged at a limited rate (a flood must not fill the disk);
// the adapter may answer a refused request (onRefused).
#pragma once

#include "common/dds/types.h"

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace cobot::dds {

struct WireError {
  std::string field;   // "task.owner_email"
  std::string reason;  // "not valid UTF-8 at byte 3 (0xC0)"
  std::string message() const { return field + ": " + reason; }
};

std::optional<WireError> validate(const msg::BookingRequest& sample);
std::optional<WireError> validate(const msg::BookingReply& sample);
std::optional<WireError> validate(const msg::CancelRequest& sample);
std::optional<WireError> validate(const msg::CancelReply& sample);
std::optional<WireError> validate(const msg::QueryRequest& sample);
std::optional<WireError> validate(const msg::QueryReply& sample);
std::optional<WireError> validate(const msg::RobotSchedule& sample);
std::optional<WireError> validate(const msg::RobotStatus& sample);
std::optional<WireError> validate(const msg::TaskEvent& sample);
std::optional<WireError> validate(const msg::SetPoseRequest& sample);
std::optional<WireError> validate(const msg::SetPoseReply& sample);
std::optional<WireError> validate(const msg::DialogInput& sample);
std::optional<WireError> validate(const msg::DialogOutput& sample);
std::optional<WireError> validate(const msg::SimClock& sample);
std::optional<WireError> validate(const msg::LaserScan& sample);
std::optional<WireError> validate(const msg::Odometry& sample);
std::optional<WireError> validate(const msg::VelocityCommand& sample);
std::optional<WireError> validate(const msg::PasserbyState& sample);
std::optional<WireError> validate(const msg::GroundTruthPose& sample);

// Logs a refused sample of `topic`, at most a few lines per topic every 10 s of wall time (the
// lines held back are counted in the next one).
void logRefusal(std::string_view topic, const WireError& error);

// The boundary as a reader passes it: validate(), and for a refusal count it in `refused` and
// log it. Returns the refusal, or nothing when the sample may be used.
template <typename T>
std::optional<WireError> admit(const T& sample, std::string_view topic, std::atomic<std::uint64_t>& refused) {
  auto error = validate(sample);
  if (error) {
    refused.fetch_add(1, std::memory_order_relaxed);
    logRefusal(topic, *error);
  }
  return error;
}

}  // namespace cobot::dds
