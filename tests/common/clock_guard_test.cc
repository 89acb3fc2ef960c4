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

TEST(ClockGuard, ASampleClaimingAHighRateDoesNotJumpFurther) {
  ClockGuard guard;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(guard.check(1'000'000, 1.0, t0), Verdict::Take);
  // 50 ms of wall at rate 1 (twice, plus the 5 s slack) reach 5.1 s, not the 1000 s a rate of
  // 10,000 would.
  EXPECT_EQ(guard.check(1'000'000 + 600'000, 10'000.0, t0 + 50ms), Verdict::TooFarAhead);
  EXPECT_EQ(guard.check(1'000'000 + 5'000, 10'000.0, t0 + 60ms), Verdict::Take);
}

TEST(ClockGuard, SmallStepsAheadDoNotAddUp) {
  ClockGuard guard;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(guard.check(1'000'000, 1.0, t0), Verdict::Take);
  EXPECT_EQ(guard.check(1'004'000, 1.0, t0 + 1ms), Verdict::Take);         // within the slack
  EXPECT_EQ(guard.check(1'008'000, 1.0, t0 + 2ms), Verdict::TooFarAhead);  // bound from the anchor
  EXPECT_EQ(guard.check(1'008'000, 1.0, t0 + 3'100ms), Verdict::Take);     // once the clock could be there
}

TEST(ClockGuard, AClockAsFastAsItCanIsBoundByTheUnpacedRate) {
  ClockGuard guard;  // unpaced_rate 10,000
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(guard.check(1'000'000, 0.0, t0), Verdict::Take);
  EXPECT_EQ(guard.check(1'000'000 + 500'000, 0.0, t0 + 50ms), Verdict::Take);  // 200x: fine
  EXPECT_EQ(guard.check(9'000'000'000'000, 0.0, t0 + 100ms), Verdict::TooFarAhead);
}

TEST(ClockGuard, AJumpIsTakenOnceTheSamplesAfterItAgree) {
  ClockGuard guard;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(guard.check(1'000'000, 1.0, t0), Verdict::Take);
  const TimeMs later = 2'000'000'000;  // a simulator started again with another epoch
  EXPECT_EQ(guard.check(later, 1.0, t0 + 50ms), Verdict::TooFarAhead);
  EXPECT_EQ(guard.check(later + 400, 1.0, t0 + 450ms), Verdict::TooFarAhead);
  EXPECT_EQ(guard.check(later + 800, 1.0, t0 + 850ms), Verdict::TooFarAhead);  // 3 samples, not yet 1 s
  EXPECT_EQ(guard.check(later + 1200, 1.0, t0 + 1250ms), Verdict::Take);
  EXPECT_EQ(guard.check(later + 1250, 1.0, t0 + 1300ms), Verdict::Take);
  EXPECT_EQ(guard.check(1'000'200, 1.0, t0 + 1350ms), Verdict::Behind);
}

TEST(ClockGuard, ABurstOfEqualOrInterruptedForgedSamplesIsNeverTaken) {
  ClockGuard guard;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(guard.check(1'000'000, 1.0, t0), Verdict::Take);
  const TimeMs far = 7'258'118'400'000;  // the latest sane time, as a fuzzer sends it again and again
  for (int i = 1; i <= 40; ++i) EXPECT_EQ(guard.check(far, 1.0, t0 + i * 50ms), Verdict::TooFarAhead) << i;
  // Rising forged samples, but the real clock's samples come in between.
  for (int i = 1; i <= 40; ++i) {
    EXPECT_EQ(guard.check(far - 1000 + i, 1.0, t0 + 2s + i * 50ms), Verdict::TooFarAhead) << i;
    EXPECT_EQ(guard.check(1'002'000 + i * 50, 1.0, t0 + 2s + i * 50ms + 1ms), Verdict::Take) << i;
  }
}

}  // namespace
}  // namespace cobot
