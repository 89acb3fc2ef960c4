// One seeded simulated run for the localization benchmark: a robot wanders a floor in the
// fleet simulator's world (sim/world: laser with range noise, wheel odometry with noise,
// passers-by stepping in front of it), the Localizer follows it from its known start pose, and
// every scan's estimate is recorded beside the ground truth. Optionally the robot is kidnapped
// (carried off without its wheels knowing) part way.
#pragma once

#include "common/geometry.h"
#include "common/map.h"
#include "common/time.h"
#include "robot/localization/localizer.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace cobot::localization::bench {

struct RunConfig {
  std::uint64_t seed = 1;
  TimeMs duration = 30 * kSecondMs;
  double range_noise = 0.02;        // metres
  double translation_noise = 0.03;  // odometry, m per sqrt(m)
  double rotation_noise = 0.03;     // rad per sqrt(rad)
  int people = 3;
  bool known_start = true;          // false: no initial pose, the localizer searches the floor
  std::optional<TimeMs> kidnap_at;  // when the robot is carried off
  double kidnap_distance = 1.0;     // metres
  double kidnap_angle = 0.5236;     // radians (30 degrees)
  LocalizerOptions localizer;
};

struct Sample {
  TimeMs t = 0;
  Pose2 truth;
  Pose2 estimate;
  LocalizationState state = LocalizationState::Ok;
  double scan_ms = 0.0;  // CPU time of addScan (one core)
};

struct RunResult {
  std::vector<Sample> samples;            // one per scan
  std::optional<TimeMs> kidnapped_at;     // 0 for a run without a known start
  std::optional<TimeMs> recovered_after;  // ms from then to a good estimate that stays good
};

// Throws std::runtime_error if no start pose with room around it is found.
RunResult simulateRun(const Map& map, const RunConfig& config);

// The estimate is good when within these of the truth.
inline constexpr double kGoodPosition = 0.15;   // metres
inline constexpr double kGoodHeading = 0.0524;  // radians (3 degrees)

}  // namespace cobot::localization::bench
