// Seeds OMPL once for the whole binary, before any planner exists.
#include "robot/navigation/planner.h"

#include <gtest/gtest.h>

int main(int argc, char** argv) {
  cobot::navigation::seedPlanners(42);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
