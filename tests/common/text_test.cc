// The small shared helpers: ASCII case folding (names compare without case, other bytes as
// they are) and the "ID@PLACE" of --robot.
#include "common/text.h"
#include "common/fleet.h"

#include <gtest/gtest.h>

namespace cobot {
namespace {

TEST(Text, AsciiCaseFoldingLeavesOtherBytesAlone) {
  EXPECT_EQ(asciiLower("Manuela VELOSO 7405"), "manuela veloso 7405");
  EXPECT_EQ(asciiLower("\xC3\x89mile"), "\xC3\x89mile");  // É is not ASCII: unchanged
  EXPECT_TRUE(equalsIgnoringAsciiCase("Brian Coltin", "brian coltin"));
  EXPECT_FALSE(equalsIgnoringAsciiCase("Brian", "Brian Coltin"));
  EXPECT_FALSE(equalsIgnoringAsciiCase("\xC3\x89mile", "\xC3\xA9mile"));  // É and é are not folded
}

TEST(Text, RobotAtSplitsAtTheFirstAtAndWantsBothParts) {
  const auto r = parseRobotAt("cobot1@Room 7405");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->robot, "cobot1");
  EXPECT_EQ(r->place, "Room 7405");
  EXPECT_FALSE(parseRobotAt("cobot1"));
  EXPECT_FALSE(parseRobotAt("@lobby"));
  EXPECT_FALSE(parseRobotAt("cobot1@"));
}

}  // namespace
}  // namespace cobot
