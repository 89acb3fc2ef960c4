// The fleet time at which the simulated fleets of the tests and benchmarks start: cobot-sim's
// --start-time (its own default is the wall clock's "now", which no test can write expectations
// against), and the fleet clock of tests that stand in for the simulator.
#pragma once

#include "common/time.h"

#include <string>

namespace cobot::testing {

inline constexpr TimeMs kFleetEpoch = 1'767'603'600'000;  // 2026-01-05T09:00:00Z, a Monday morning

// kFleetEpoch as cobot-sim's --start-time takes it, "2026-01-05T09:00:00Z".
inline std::string fleetEpochText() { return formatIso8601(kFleetEpoch); }

}  // namespace cobot::testing
