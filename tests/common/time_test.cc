#include "common/time.h"

#include <gtest/gtest.h>

#include <limits>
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

TEST(Time, RelativeTimesAndExtremesNeverOverflow) {
  constexpr TimeMs kMax = std::numeric_limits<TimeMs>::max();
  EXPECT_EQ(parseTime("+1m", kMax - 10), std::nullopt);  // now + 1m would overflow
  EXPECT_EQ(parseTime("+1m", 0), std::optional<TimeMs>(kMinuteMs));
  std::string many = "+";
  for (int i = 0; i < 200'000; ++i) many += "999999d";  // each term allowed, their sum not
  EXPECT_EQ(parseTime(many, 0), std::nullopt);
  EXPECT_EQ(parseTime("+-5m", 0), std::nullopt);
  EXPECT_EQ(addTimes(kMax, 1), std::nullopt);
  EXPECT_EQ(addTimes(std::numeric_limits<TimeMs>::min(), -1), std::nullopt);
  EXPECT_EQ(addTimes(kEarliestTime, kHourMs), std::optional<TimeMs>(kEarliestTime + kHourMs));
  // Far outside gmtime's years the number is written as it is.
  EXPECT_EQ(formatIso8601(kMax), std::to_string(kMax) + " ms since 1970");
  EXPECT_EQ(formatIso8601(std::numeric_limits<TimeMs>::min()),
            std::to_string(std::numeric_limits<TimeMs>::min()) + " ms since 1970");
  EXPECT_EQ(formatIso8601(kEarliestTime), "2000-01-01T00:00:00Z");
  EXPECT_EQ(formatIso8601(kLatestTime), "2200-01-01T00:00:00Z");
  EXPECT_TRUE(isSaneTime(kEarliestTime));
  EXPECT_FALSE(isSaneTime(kLatestTime));
  EXPECT_FALSE(isSaneTime(0));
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
