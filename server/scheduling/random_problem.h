// Synthetic office-like scheduling problems for tests and benchmarks: places scattered over
// a floor, travel at walking speed, tasks with service times and windows of some slack.
// Deterministic for a seed.
#pragma once

#include "server/scheduling/problem.h"

#include <cstdint>

namespace cobot::scheduling {

struct RandomProblemOptions {
  std::size_t robots = 2;
  std::size_t tasks = 10;
  std::size_t locations = 30;
  double floor_width_m = 80.0;
  double floor_depth_m = 30.0;
  double speed_mps = 0.5;
  TimeMs horizon = 2 * kHourMs;      // window starts fall in [now, now + horizon]
  TimeMs min_slack = 5 * kMinuteMs;  // window length = duration + slack in [min, max]
  TimeMs max_slack = 40 * kMinuteMs;
  double delivery_share = 0.3;  // blocks whose exit differs from their entry
  double pinned_share = 0.0;    // tasks pinned to a random robot
  std::uint64_t seed = 1;
};

Problem randomProblem(const RandomProblemOptions& options);

// Options for an office-like instance of `tasks` tasks on `robots` robots whose horizon and
// window slack grow with the tasks per robot, so that instances stay feasible as they grow.
RandomProblemOptions sizedOfficeInstance(std::size_t robots, std::size_t tasks, std::uint64_t seed);

}  // namespace cobot::scheduling
