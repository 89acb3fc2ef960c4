#include "common/geometry.h"

#include <gtest/gtest.h>

#include <numbers>

namespace cobot {
namespace {

TEST(Geometry, NormalizesAngles) {
  EXPECT_NEAR(normalizeAngle(3 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(normalizeAngle(-std::numbers::pi / 2 - 2 * std::numbers::pi), -std::numbers::pi / 2, 1e-12);
}

TEST(Geometry, ComposeInverseBetween) {
  const Pose2 a{1, 2, 0.5}, b{-3, 0.5, -2.0};
  const Pose2 d = between(a, b);
  const Pose2 back = compose(a, d);
  EXPECT_NEAR(back.x, b.x, 1e-12);
  EXPECT_NEAR(back.y, b.y, 1e-12);
  EXPECT_NEAR(back.theta, b.theta, 1e-12);
  const Pose2 id = compose(a, inverse(a));
  EXPECT_NEAR(id.x, 0, 1e-12);
  EXPECT_NEAR(id.theta, 0, 1e-12);
}

TEST(Geometry, DistancesAndIntersections) {
  const Segment s{{0, 0}, {10, 0}};
  EXPECT_DOUBLE_EQ(distancePointToSegment({5, 3}, s), 3.0);
  EXPECT_DOUBLE_EQ(distancePointToSegment({-4, 3}, s), 5.0);
  EXPECT_TRUE(segmentsIntersect(s, {{5, -1}, {5, 1}}));
  EXPECT_FALSE(segmentsIntersect(s, {{5, 1}, {5, 2}}));
  EXPECT_DOUBLE_EQ(distanceSegmentToSegment(s, {{5, 1}, {5, 2}}), 1.0);
  auto hit = rayIntersect({5, -2}, {0, 1}, s);
  ASSERT_TRUE(hit);
  EXPECT_DOUBLE_EQ(*hit, 2.0);
  EXPECT_FALSE(rayIntersect({5, -2}, {0, -1}, s));
}

}  // namespace
}  // namespace cobot
