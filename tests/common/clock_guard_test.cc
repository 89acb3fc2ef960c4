// The fleet clock follower's guard: the clock runs on at its rate, a forged sample far ahead is
// refused and does not stop the clock, and a real jump (a simulator started again later) is
// taken once the samples after it agree.
#include "common/clock_guard.h"

#include <gtest/gtest.h>

namespace cobot {
namespace {

using namespace std::chrono_literals;
using Verdict = ClockGuard::Verdict;

TEST(ClockGuard, TakesTheClockAsItRunsAndNothingBehindIt) {
  ClockGuard guard;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(guard.check(1'000'000, 10.0, t0), Verdict::Take);  // the first sample, whatever it is
  EXPECT_EQ(guard.check(1'000'500, 10.0, t0 + 50ms), Verdict::Take);
  EXPECT_EQ(guard.check(1'000'400, 10.0, t0 + 60ms), Verdict::Behind);
  // A process that was paused for a while catches up: 10 s of wall at rate 10 is 100 s.
  EXPECT_EQ(guard.check(1'100'500, 10.0, t0 + 10'050ms), Verdict::Take);
}

TEST(ClockGuard, ASampleFarAheadIsRefusedAndTheClockGoesOn) {
  ClockGuard guard;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(guard.check(1'000'000, 1.0, t0), Verdict::Take);
  EXPECT_EQ(guard.check(9'000'000'000'000, 1.0, t0 + 50ms), Verdict::TooFarAhead);  // a year on
  EXPECT_EQ(guard.check(1'000'100, 1.0, t0 + 100ms), Verdict::Take);
  // Forged samples that disagree with each other never add up to a jump.
  EXPECT_EQ(guard.check(5'000'000'000'000, 1.0, t0 + 150ms), Verdict::TooFarAhead);
  EXPECT_EQ(guard.check(9'000'000'000'000, 1.0, t0 + 200ms), Verdict::TooFarAhead);
  EXPECT_EQ(guard.check(6'000'000'000'000, 1.0, t0 + 250ms), Verdict::TooFarAhead);
  EXPECT_EQ(guard.check(1'000'300, 1.0, t0 + 300ms), Verdict::Take);
}

TEST(ClockGuard, AJumpIsTakenOnceTheSamplesAfterItAgree) {
  ClockGuard guard;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(guard.check(1'000'000, 1.0, t0), Verdict::Take);
  const TimeMs later = 2'000'000'000;  // a simulator started again with another epoch
  EXPECT_EQ(guard.check(later, 1.0, t0 + 50ms), Verdict::TooFarAhead);
  EXPECT_EQ(guard.check(later + 50, 1.0, t0 + 100ms), Verdict::TooFarAhead);
  EXPECT_EQ(guard.check(later + 100, 1.0, t0 + 150ms), Verdict::Take);
  EXPECT_EQ(guard.check(later + 150, 1.0, t0 + 200ms), Verdict::Take);
  EXPECT_EQ(guard.check(1'000'200, 1.0, t0 + 250ms), Verdict::Behind);
}

}  // namespace
}  // namespace cobot
