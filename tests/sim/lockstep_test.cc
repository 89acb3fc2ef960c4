// The simulator's lockstep: the clock waits for a robot whose control loop is a period behind,
// not for one that is within it, lets a silent one go and follows it again once it ticks.
#include "sim/world/lockstep.h"

#include <gtest/gtest.h>

namespace cobot::sim {
namespace {

using Robots = std::vector<std::string>;

TEST(Lockstep, TheClockWaitsForARobotAControlPeriodBehind) {
  Lockstep lockstep(50);
  const std::map<std::string, TimeMs> ticks{{"cobot1", 1000}, {"cobot2", 960}};
  EXPECT_EQ(lockstep.behind(ticks, 1000), Robots{});
  EXPECT_EQ(lockstep.behind(ticks, 1009), Robots{});
  EXPECT_EQ(lockstep.behind(ticks, 1010), (Robots{"cobot2"}));
  EXPECT_EQ(lockstep.behind(ticks, 1050), (Robots{"cobot1", "cobot2"}));
  EXPECT_EQ(lockstep.behind({}, 1050), Robots{});  // no robot up: nothing to wait for
}

TEST(Lockstep, ASilentRobotIsLetGoUntilItTicksAgain) {
  Lockstep lockstep(50);
  std::map<std::string, TimeMs> ticks{{"cobot1", 1000}, {"cobot2", 2000}};
  ASSERT_EQ(lockstep.behind(ticks, 2000), (Robots{"cobot1"}));
  lockstep.letGo({"cobot1"}, ticks);
  EXPECT_EQ(lockstep.behind(ticks, 2000), Robots{});
  EXPECT_EQ(lockstep.behind(ticks, 5000), (Robots{"cobot2"}));  // the other is still followed
  ticks["cobot1"] = 5000;                                       // restarted: ticking again
  ticks["cobot2"] = 5000;
  EXPECT_EQ(lockstep.behind(ticks, 5000), Robots{});
  EXPECT_EQ(lockstep.behind(ticks, 5050), (Robots{"cobot1", "cobot2"}));
}

}  // namespace
}  // namespace cobot::sim
