#include "common/time.h"

#include <gtest/gtest.h>

#include <thread>

namespace cobot {
namespace {

TEST(Time, FormatsAndParsesIso8601) {
  const TimeMs t = 1797085800000;  // 2026-12-12T14:30:00Z
  EXPECT_EQ(formatIso8601(t), "2026-12-12T14:30:00Z");
  EXPECT_EQ(parseTime("2026-12-12T14:30:00Z", 0), t);
  EXPECT_EQ(parseTime("2026-12-12T14:30", 0), t);
  EXPECT_EQ(parseTime("2026-12-12T15:30:00+01:00", 0), t);
  EXPECT_EQ(parseTime("2026-12-12T14:30:00.250Z", 0), t + 250);
  EXPECT_EQ(formatIso8601(t + 250), "2026-12-12T14:30:00.250Z");
  EXPECT_EQ(parseTime(formatIso8601(t + 7), 0), t + 7);
}

TEST(Time, ParsesRelativeTimesFromTheFleetClock) {
  const TimeMs now = 1'000'000;
  EXPECT_EQ(parseTime("+10m", now), now + 10 * kMinuteMs);
  EXPECT_EQ(parseTime("+90s", now), now + 90 * kSecondMs);
  EXPECT_EQ(parseTime("+1h30m", now), now + 90 * kMinuteMs);
  EXPECT_EQ(parseTime("now", now), now);
  EXPECT_EQ(parseTime("12345", now), 12345);
}

TEST(Time, RejectsGarbage) {
  for (const char* bad : {"", "+", "+10", "+10x", "tomorrow", "2026-13-01T00:00", "2026-12-12T25:00",
                          "2026-12-12T14:30:00Zjunk", "+99999999h"})
    EXPECT_FALSE(parseTime(bad, 0).has_value()) << bad;
}

TEST(SimClock, OnlyMovesForwardAndWakesWaiters) {
  SimClock clock(1000);
  EXPECT_FALSE(clock.started());
  clock.set(500);
  EXPECT_EQ(clock.now(), 1000);
  std::thread setter([&] { clock.set(5000, 10.0); });
  EXPECT_TRUE(clock.waitUntil(5000, std::chrono::seconds(10)));
  setter.join();
  EXPECT_EQ(clock.now(), 5000);
  EXPECT_DOUBLE_EQ(clock.rate(), 10.0);
  EXPECT_TRUE(clock.started());
  EXPECT_FALSE(clock.waitUntil(6000, std::chrono::milliseconds(20)));
}

TEST(SystemClock, ReadsWallTime) {
  SystemClock clock;
  const TimeMs a = clock.now();
  EXPECT_GT(a, 1'700'000'000'000);  // after 2023
  EXPECT_TRUE(clock.waitUntil(a + 5, std::chrono::seconds(1)));
}

}  // namespace
}  // namespace cobot
