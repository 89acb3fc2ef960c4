#include "robot/navigation/planner.h"

#include "common/travel_oracle.h"
#include "tests/navigation/worlds.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace cobot::navigation {
namespace {

using testing::corridorWithRooms;
using testing::minClearance;
using testing::uShape;

Plan expectPlan(const PlanResult& r) {
  if (const auto* f = std::get_if<PlanFailure>(&r)) ADD_FAILURE() << "no plan: " << f->reason;
  const auto* p = std::get_if<Plan>(&r);
  return p ? *p : Plan{};
}

void expectSound(const Plan& plan, const Pose2& start, const Pose2& goal, const Map& map, const PlannerOptions& o) {
  ASSERT_GE(plan.points.size(), 2u);
  EXPECT_EQ(plan.points.front(), start.position());
  EXPECT_EQ(plan.points.back(), goal.position());
  EXPECT_DOUBLE_EQ(plan.goal_heading, goal.theta);
  EXPECT_NEAR(plan.length, pathLength(plan.points), 1e-9);
  EXPECT_GE(minClearance(plan.points, map.walls()), o.clearance() - 1e-9);
}

TEST(GlobalPlanner, JoinsEveryPairOfRoomsThroughTheDoors) {
  const Map map = corridorWithRooms();
  const PlannerOptions o;
  GlobalPlanner planner(map, o);
  EXPECT_GT(planner.roadmapMilestones(), 20u);
  for (const Place& a : map.places())
    for (const Place& b : map.places()) {
      if (&a == &b) continue;
      SCOPED_TRACE(a.id + " -> " + b.id);
      const Plan plan = expectPlan(planner.plan(a.pose, b.pose));
      expectSound(plan, a.pose, b.pose, map, o);
    }
}

// Within 5% of the visibility-graph optimum (whose round corners are circumscribed polygons,
// so it may be a hair longer than the true optimum).
void expectNearOptimal(const Plan& plan, const Map& map, const Pose2& a, const Pose2& b) {
  const TravelOracle oracle(map, {PlannerOptions{}.clearance(), 0.5});
  const auto optimum = oracle.distance(a.position(), b.position());
  ASSERT_TRUE(optimum.has_value());
  EXPECT_GE(plan.length, 0.99 * *optimum);
  EXPECT_LE(plan.length, 1.05 * *optimum);
}

TEST(GlobalPlanner, RoomToRoomIsNearTheShortestPathThroughBothDoors) {
  const Map map = corridorWithRooms();
  GlobalPlanner planner(map);
  const Pose2 a{3, 4.5, 0}, b{21, 4.5, 0};
  const Plan plan = expectPlan(planner.plan(a, b));
  EXPECT_GE(plan.length, 18.0);
  expectNearOptimal(plan, map, a, b);
}

TEST(GlobalPlanner, GoesAroundTheUShape) {
  const Map map = uShape();
  const PlannerOptions o;
  GlobalPlanner planner(map, o);
  const Pose2 start{6, 5, 0}, goal{10, 5, 1.0};
  const Plan plan = expectPlan(planner.plan(start, goal));
  expectSound(plan, start, goal, map, o);
  EXPECT_GT(plan.length, 12.8);  // through the arm's end and the base's corner, with no clearance
  expectNearOptimal(plan, map, start, goal);
}

TEST(GlobalPlanner, StraightLineWhenInView) {
  const Map map = uShape();
  GlobalPlanner planner(map);
  const Plan plan = expectPlan(planner.plan({1, 1, 0}, {1, 9, 0}));
  EXPECT_EQ(plan.points.size(), 2u);
  EXPECT_NEAR(plan.length, 8.0, 1e-12);
}

TEST(GlobalPlanner, ClosedRoomIsUnreachable) {
  std::vector<Segment> walls = testing::box(0, 0, 20, 10);
  testing::append(walls, testing::box(12, 3, 16, 7));
  const Map map("closed", walls, {});
  GlobalPlanner planner(map);
  const PlanResult r = planner.plan({2, 2, 0}, {14, 5, 0});
  ASSERT_TRUE(std::holds_alternative<PlanFailure>(r));
  EXPECT_EQ(std::get<PlanFailure>(r).error, PlanError::Unreachable);
  EXPECT_FALSE(std::get<PlanFailure>(r).reason.empty());
}

TEST(GlobalPlanner, DoorNarrowerThanTheRobotIsUnreachable) {
  std::vector<Segment> walls = testing::box(0, 0, 20, 10);
  walls.push_back({{10, 0}, {10, 4.7}});
  walls.push_back({{10, 5.3}, {10, 10}});  // 0.6 m gap < 2 * 0.35
  const Map map("narrow", walls, {});
  GlobalPlanner planner(map);
  const PlanResult r = planner.plan({5, 5, 0}, {15, 5, 0});
  ASSERT_TRUE(std::holds_alternative<PlanFailure>(r));
  EXPECT_EQ(std::get<PlanFailure>(r).error, PlanError::Unreachable);
}

TEST(GlobalPlanner, GoalOrStartInAWallIsRejected) {
  const Map map = uShape();
  GlobalPlanner planner(map);
  const PlanResult in_wall = planner.plan({1, 1, 0}, {8, 5, 0});
  ASSERT_TRUE(std::holds_alternative<PlanFailure>(in_wall));
  EXPECT_EQ(std::get<PlanFailure>(in_wall).error, PlanError::GoalInCollision);
  EXPECT_NE(std::get<PlanFailure>(in_wall).reason.find("from a wall"), std::string::npos);
  const PlanResult near_wall = planner.plan({1, 1, 0}, {8.3, 5, 0});  // 0.3 m < 0.35 m
  ASSERT_TRUE(std::holds_alternative<PlanFailure>(near_wall));
  EXPECT_EQ(std::get<PlanFailure>(near_wall).error, PlanError::GoalInCollision);
  const PlanResult off_map = planner.plan({1, 1, 0}, {40, 5, 0});
  ASSERT_TRUE(std::holds_alternative<PlanFailure>(off_map));
  EXPECT_EQ(std::get<PlanFailure>(off_map).error, PlanError::GoalInCollision);
  const PlanResult start = planner.plan({8.1, 5, 0}, {1, 1, 0});
  ASSERT_TRUE(std::holds_alternative<PlanFailure>(start));
  EXPECT_EQ(std::get<PlanFailure>(start).error, PlanError::StartInCollision);
}

TEST(GlobalPlanner, StartCloserThanTheMarginStillLeaves) {
  const Map map = uShape();
  const PlannerOptions o;
  GlobalPlanner planner(map, o);
  const Pose2 start{8.3, 5, 0};  // 0.3 m from the U's base: within the margin, outside the radius
  const Plan plan = expectPlan(planner.plan(start, {1, 1, 0}));
  ASSERT_GE(plan.points.size(), 2u);
  EXPECT_GE(minClearance(plan.points, map.walls(), 1), o.clearance() - 1e-9);
}

TEST(GlobalPlanner, AStartEstimateSlightlyInsideTheRadiusStillLeaves) {
  const Map map = uShape();
  const PlannerOptions o;
  GlobalPlanner planner(map, o);
  // 0.2 m from the U's base: the estimate puts the robot's edge 5 cm into the wall.
  const Plan plan = expectPlan(planner.plan({8.2, 5, 0}, {1, 1, 0}));
  ASSERT_GE(plan.points.size(), 2u);
  EXPECT_GE(minClearance(plan.points, map.walls(), 1), o.clearance() - 1e-9);
}

TEST(GlobalPlanner, PlansAroundExtraObstaclesOnlyWhenGiven) {
  std::vector<Segment> walls = testing::box(0, 0, 20, 6);
  const Map map("hall", walls, {});
  const PlannerOptions o;
  GlobalPlanner planner(map, o);
  const Pose2 start{2, 3, 0}, goal{18, 3, 0};
  EXPECT_NEAR(expectPlan(planner.plan(start, goal)).length, 16.0, 1e-9);
  const std::vector<Circle> person{{{10, 3}, 0.3}};
  const Plan around = expectPlan(planner.plan(start, goal, person));
  expectSound(around, start, goal, map, o);
  EXPECT_GT(around.length, 16.0);
  EXPECT_LT(around.length, 17.0);
  double nearest = 1e9;
  for (std::size_t i = 1; i < around.points.size(); ++i)
    nearest = std::min(nearest, distancePointToSegment({10, 3}, {around.points[i - 1], around.points[i]}));
  EXPECT_GE(nearest, 0.3 + o.clearance() - 1e-9);
  // The obstacles were for that query only.
  EXPECT_NEAR(expectPlan(planner.plan(start, goal)).length, 16.0, 1e-9);
}

TEST(GlobalPlanner, ObstaclesThatCloseTheOnlyWayMakeItUnreachable) {
  const Map map = corridorWithRooms();
  GlobalPlanner planner(map);
  const std::vector<Circle> blocking{{{9, 2.5}, 0.2}};  // just inside door 1
  const PlanResult r = planner.plan({3, 4.5, 0}, {9, 4.5, 0}, blocking);
  ASSERT_TRUE(std::holds_alternative<PlanFailure>(r));
  EXPECT_EQ(std::get<PlanFailure>(r).error, PlanError::Unreachable);
}

TEST(PlannerOptions, RejectsNonsense) {
  PlannerOptions o;
  o.robot_radius = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_THROW(GlobalPlanner(testing::uShape(), o), std::invalid_argument);
}

}  // namespace
}  // namespace cobot::navigation

namespace cobot::navigation {
namespace {

TEST(GlobalPlanner, JoinsEveryPairOfPlacesOfTheDefaultMapKeepingClearance) {
  if (!std::filesystem::exists(defaultMapPath())) GTEST_SKIP() << "no default map";
  auto loaded = loadMap(defaultMapPath());
  ASSERT_TRUE(std::holds_alternative<Map>(loaded)) << std::get<MapError>(loaded).message();
  const Map& map = std::get<Map>(loaded);
  const PlannerOptions o;
  GlobalPlanner planner(map, o);
  const TravelOracle oracle(map, {o.clearance(), 0.5});
  const auto& places = map.places();
  ASSERT_GT(places.size(), 10u);
  for (std::size_t i = 0; i < places.size(); ++i)
    for (std::size_t j = i + 1; j < places.size(); ++j) {
      SCOPED_TRACE(places[i].id + " -> " + places[j].id);
      const Plan plan = expectPlan(planner.plan(places[i].pose, places[j].pose));
      ASSERT_GE(plan.points.size(), 2u);
      EXPECT_GE(minClearance(plan.points, map.walls()), o.clearance() - 1e-9);
      const auto optimum = oracle.placeDistance(i, j);
      ASSERT_TRUE(optimum.has_value());
      EXPECT_LE(plan.length, 1.08 * *optimum);
    }
}

}  // namespace
}  // namespace cobot::navigation
