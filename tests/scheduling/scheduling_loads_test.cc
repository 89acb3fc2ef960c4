// Loads and pickup-and-delivery pairs in the scheduler core: validation, the checker catching
// each violation, the heuristic's schedules passing it and agreeing with brute force on tiny
// instances, interleaved pairs, the booking fast path with a new pair, the problem JSON.
#include "server/scheduling/checker.h"
#include "server/scheduling/problem_json.h"
#include "server/scheduling/random_problem.h"
#include "server/scheduling/solver.h"
#include "tests/scheduling/solution_checks.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace cobot::scheduling {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

// A line of places 0..n-1, one minute apart.
TravelMatrix lineMatrix(std::size_t n) {
  TravelMatrix m;
  m.ms.assign(n, std::vector<TimeMs>(n, 0));
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) m.ms[a][b] = (a > b ? a - b : b - a) * static_cast<TimeMs>(kMinuteMs);
  }
  return m;
}

Task stop(TaskId id, Location at, std::int64_t demand, TimeMs end = kHourMs) {
  Task t;
  t.id = id;
  t.entry = at;
  t.exit = at;
  t.duration = 0;
  t.window_start = 0;
  t.window_end = end;
  t.demand = demand;
  return t;
}

Robot depotRobot(std::string id, std::int64_t capacity) {
  Robot r{std::move(id), 0, 0, Location{0}};
  r.capacity = capacity;
  return r;
}

SolveOptions heuristicOptions(std::uint64_t seed = 1, std::size_t iterations = 300) {
  SolveOptions o;
  o.solver = SolverKind::Heuristic;
  o.seed = seed;
  o.max_iterations = iterations;
  o.budget = std::chrono::milliseconds(5000);
  return o;
}

std::vector<TaskId> idsOn(const Solution& s, std::size_t robot) {
  std::vector<TaskId> out;
  for (const PlannedTask& t : s.schedule.robots.at(robot).tasks) out.push_back(t.id);
  return out;
}

// An office-like problem whose tasks become `pairs` pickup-and-delivery pairs (demand 1..3)
// and singles (demand 1), with robots of the given capacity returning to where they started.
Problem pickupDeliveryProblem(std::size_t robots, std::size_t pairs, std::size_t singles, std::int64_t capacity,
                              std::uint64_t seed) {
  Problem p = randomProblem({.robots = robots,
                             .tasks = 2 * pairs + singles,
                             .locations = 12,
                             .horizon = 40 * kMinuteMs,
                             .min_slack = 10 * kMinuteMs,
                             .max_slack = 40 * kMinuteMs,
                             .seed = seed});
  std::mt19937_64 rng(seed);
  for (std::size_t k = 0; k < pairs; ++k) {
    Task& pickup = p.tasks[2 * k];
    Task& delivery = p.tasks[2 * k + 1];
    pickup.demand = 1 + static_cast<std::int64_t>(rng() % 3);
    delivery.demand = -pickup.demand;
    // The delivery's window may not end before the pickup's begins.
    delivery.window_end =
        std::max(delivery.window_end, pickup.window_start + pickup.duration + delivery.duration + 20 * kMinuteMs);
    p.pairs.push_back({pickup.id, delivery.id});
  }
  for (std::size_t i = 2 * pairs; i < p.tasks.size(); ++i) p.tasks[i].demand = 1;
  for (Robot& r : p.robots) {
    r.capacity = capacity;
    r.end_location = r.location;
    r.end_by = 4 * kHourMs;
  }
  return p;
}

// --- validation ---------------------------------------------------------------------------

TEST(LoadsValidationTest, BadPairsAndCapacitiesNameTheirField) {
  Problem base;
  base.travel = lineMatrix(3);
  base.robots = {depotRobot("r1", 2)};
  base.tasks = {stop(1, 1, 1), stop(2, 2, -1), stop(3, 2, 1)};
  base.pairs = {{1, 2}};
  EXPECT_FALSE(validateProblem(base));

  auto invalid = [&](auto change) {
    Problem p = base;
    change(p);
    const auto v = validateProblem(p);
    return v ? v->message() : std::string("valid");
  };
  EXPECT_THAT(invalid([](Problem& p) { p.pairs = {{1, 9}}; }), HasSubstr("pairs[0].delivery: no task with id 9"));
  EXPECT_THAT(invalid([](Problem& p) {
                p.pairs = {{1, 2}, {3, 2}};
              }),
              HasSubstr("pairs[1].delivery: task 2 is in another pair"));
  EXPECT_THAT(invalid([](Problem& p) {
                p.pairs = {{3, 3}};
              }),
              HasSubstr("pairs[0]: pickup and delivery are the same task"));
  EXPECT_THAT(invalid([](Problem& p) { p.tasks[0].robot = "r1"; }),
              HasSubstr("pairs[0]: pickup and delivery are pinned differently"));
  EXPECT_THAT(invalid([](Problem& p) {
                p.tasks[1].robot = p.tasks[0].robot = "r1";
                p.tasks[1].first = true;
              }),
              HasSubstr("pairs[0].delivery: a delivery cannot be first"));
  EXPECT_THAT(invalid([](Problem& p) { p.robots[0].capacity = -1; }), HasSubstr("robots[0].capacity: negative"));
}

// --- checker ------------------------------------------------------------------------------

TEST(LoadsCheckerTest, CatchesLoadAndPairViolations) {
  Problem p;
  p.travel = lineMatrix(5);
  p.robots = {depotRobot("r1", 2), depotRobot("r2", 2)};
  p.tasks = {stop(1, 1, 2), stop(2, 2, -2), stop(3, 3, 1), stop(4, 4, 1)};
  p.pairs = {{1, 2}};
  const TimeMs m = kMinuteMs;
  // Over capacity after task 3 (2 + 1), and task 4's delivery of nothing is fine on its own.
  Schedule over{{{"r1", {{1, m, m}, {3, 3 * m, 3 * m}, {2, 4 * m, 4 * m}}}, {"r2", {{4, 4 * m, 4 * m}}}}};
  EXPECT_THAT(checkSchedule(p, over),
              Contains(HasSubstr("robot 'r1' carries a load of 3 after task 3, outside [0, 2]")));
  // The delivery before its pickup: the load also goes below zero.
  Schedule backwards{
      {{"r1", {{2, 2 * m, 2 * m}, {1, 3 * m, 3 * m}, {3, 5 * m, 5 * m}, {4, 6 * m, 6 * m}}}, {"r2", {}}}};
  const auto b = checkSchedule(p, backwards);
  EXPECT_THAT(b, Contains(HasSubstr("pickup 1 and delivery 2: the delivery comes before the pickup on 'r1'")));
  EXPECT_THAT(b, Contains(HasSubstr("carries a load of -2 after task 2")));
  // Pickup and delivery on different robots.
  Schedule split{{{"r1", {{1, m, m}, {3, 3 * m, 3 * m}}}, {"r2", {{2, 2 * m, 2 * m}, {4, 4 * m, 4 * m}}}}};
  EXPECT_THAT(checkSchedule(p, split),
              Contains(HasSubstr("pickup 1 and delivery 2 are on different robots ('r1', 'r2')")));
  // And a valid one passes.
  Schedule good{{{"r1", {{1, m, m}, {2, 2 * m, 2 * m}, {3, 3 * m, 3 * m}, {4, 4 * m, 4 * m}}}, {"r2", {}}}};
  EXPECT_THAT(checkSchedule(p, good), IsEmpty());
}

// --- heuristic ----------------------------------------------------------------------------

TEST(LoadsHeuristicTest, CapacityForcesMoreRobots) {
  Problem p;
  p.travel = lineMatrix(4);
  p.robots = {depotRobot("r1", 3), depotRobot("r2", 3), depotRobot("r3", 3)};
  p.tasks = {stop(1, 1, 2), stop(2, 2, 2), stop(3, 3, 2)};
  p.objective = Objective::vehiclesThenDistance();
  const Solution three = solved(solve(p, heuristicOptions()));
  expectValid(p, three);
  const auto used = std::count_if(three.schedule.robots.begin(), three.schedule.robots.end(),
                                  [](const RobotPlan& plan) { return !plan.tasks.empty(); });
  EXPECT_EQ(used, 3);  // any two tasks carry 4 > 3
  for (Robot& r : p.robots) r.capacity = 6;
  const Solution one = solved(solve(p, heuristicOptions()));
  expectValid(p, one);
  EXPECT_NEAR(one.objective, Objective::vehiclesThenDistance().vehicle + 6.0 * kMinuteMs, 1e-6);
}

TEST(LoadsHeuristicTest, PairsInterleaveWhenTheCapacityAllows) {
  // Pickup A at 1, pickup B at 2, delivery A at 3, delivery B at 4; no depot to return to.
  Problem p;
  p.travel = lineMatrix(5);
  p.robots = {depotRobot("r1", 2)};
  p.robots[0].end_location.reset();
  p.tasks = {stop(1, 1, 1), stop(2, 3, -1), stop(3, 2, 1), stop(4, 4, -1)};
  p.pairs = {{1, 2}, {3, 4}};
  p.objective = Objective::vehiclesThenDistance();
  const Solution both = solved(solve(p, heuristicOptions()));
  expectValid(p, both);
  EXPECT_EQ(idsOn(both, 0), (std::vector<TaskId>{1, 3, 2, 4}));
  p.robots[0].capacity = 1;  // one at a time: 1, 3 (deliver A), then back to 2 and on to 4
  const Solution single = solved(solve(p, heuristicOptions()));
  expectValid(p, single);
  EXPECT_EQ(idsOn(single, 0), (std::vector<TaskId>{1, 2, 3, 4}));
  EXPECT_NEAR(single.objective - both.objective, 2.0 * kMinuteMs, 1e-6);
}

TEST(LoadsHeuristicTest, RandomPickupDeliveryInstancesGiveValidSchedules) {
  int solved_count = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Problem p = pickupDeliveryProblem(3, 10, 6, 4, seed);
    p.objective = seed % 2 ? Objective::cobot() : Objective::vehiclesThenDistance(1e6);
    const auto result = solve(p, heuristicOptions(seed));
    if (const auto* i = std::get_if<Infeasible>(&result)) {
      EXPECT_FALSE(i->reason.empty());
      continue;
    }
    ++solved_count;
    expectValid(p, solved(result));
  }
  EXPECT_GE(solved_count, 4);
}

TEST(LoadsHeuristicTest, AgreesWithBruteForceOnTinyInstances) {
  int compared = 0, infeasible = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const std::size_t robots = 1 + seed % 2;
    Problem p = pickupDeliveryProblem(robots, 3, 2, 3, seed * 31);
    p.objective = seed % 3 ? Objective::vehiclesThenDistance(1e6) : Objective::cobot();
    SolveOptions brute_options;
    brute_options.solver = SolverKind::BruteForce;
    const auto brute = solve(p, brute_options);
    const auto heuristic = solve(p, heuristicOptions(seed));
    if (std::holds_alternative<Infeasible>(brute)) {
      ++infeasible;
      EXPECT_TRUE(std::holds_alternative<Infeasible>(heuristic)) << "seed " << seed;
      continue;
    }
    const Solution& b = solved(brute);
    const Solution& h = solved(heuristic);
    expectValid(p, b);
    expectValid(p, h);
    EXPECT_NEAR(h.objective, b.objective, 1e-6 * std::max(1.0, b.objective)) << "seed " << seed;
    ++compared;
  }
  EXPECT_GE(compared, 6) << infeasible << " infeasible";
}

TEST(LoadsDynamicProgramTest, AgreesWithBruteForceOnOneRobotWithPairsAndCapacity) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Problem p = pickupDeliveryProblem(1, 3, 2, 3, seed * 17);
    p.objective = seed % 2 ? Objective::vehiclesThenDistance(1e6) : Objective::cobot();
    SolveOptions brute_options, dp_options;
    brute_options.solver = SolverKind::BruteForce;
    dp_options.solver = SolverKind::Dp;
    const auto brute = solve(p, brute_options);
    const auto dp = solve(p, dp_options);
    ASSERT_EQ(std::holds_alternative<Infeasible>(brute), std::holds_alternative<Infeasible>(dp)) << "seed " << seed;
    if (std::holds_alternative<Infeasible>(brute)) continue;
    const Solution& b = solved(brute);
    const Solution& d = solved(dp);
    expectValid(p, d);
    EXPECT_TRUE(d.proven_optimal);
    EXPECT_NEAR(d.objective, b.objective, 1e-6 * std::max(1.0, b.objective)) << "seed " << seed;
    ++compared;
  }
  EXPECT_GE(compared, 6);
}

TEST(LoadsHeuristicTest, DemandOverEveryCapacityIsProvenInfeasible) {
  Problem p;
  p.travel = lineMatrix(3);
  p.robots = {depotRobot("r1", 2)};
  p.tasks = {stop(1, 1, 3), stop(2, 2, -3)};
  p.pairs = {{1, 2}};
  const auto result = solve(p, heuristicOptions());
  const auto* i = std::get_if<Infeasible>(&result);
  ASSERT_NE(i, nullptr);
  EXPECT_TRUE(i->proven);
  EXPECT_THAT(i->reason, HasSubstr("does not fit any robot's capacity"));
  EXPECT_EQ(i->tasks, (std::vector<TaskId>{1, 2}));
}

TEST(LoadsHeuristicTest, MipAndAutoHandPairsToTheHeuristicButAutoProvesOneRobot) {
  // The MIP does not model loads and pairs; Auto gives one robot to the dynamic program, which does.
  for (std::size_t robots : {1, 2}) {
    const Problem p = pickupDeliveryProblem(robots, 3, 0, 4, 5);
    for (SolverKind kind : {SolverKind::Mip, SolverKind::Auto}) {
      SolveOptions o = heuristicOptions();
      o.solver = kind;
      const SolveResult result = solve(p, o);
      const Solution& s = solved(result);
      expectValid(p, s);
      const bool dp = kind == SolverKind::Auto && robots == 1;
      EXPECT_EQ(s.solver, dp ? "dp" : "heuristic") << robots << " robots, " << toString(kind);
      EXPECT_EQ(s.proven_optimal, dp);
    }
  }
}

TEST(LoadsInsertTest, NewPairGoesInTogetherPickupFirst) {
  Problem p = pickupDeliveryProblem(2, 6, 4, 4, 3);
  const Problem before = [&] {
    Problem q = p;
    q.tasks.resize(q.tasks.size() - 2);  // the last two singles stand in for the new pair
    return q;
  }();
  const Schedule current = solved(solve(before, heuristicOptions())).schedule;
  Task& pickup = p.tasks[p.tasks.size() - 2];
  Task& delivery = p.tasks.back();
  pickup.demand = 1;
  delivery.demand = -1;
  delivery.window_end = std::max(delivery.window_end, pickup.window_end + delivery.duration + 30 * kMinuteMs);
  p.pairs.push_back({pickup.id, delivery.id});
  const Solution s = solved(insertTask(p, current, pickup.id, heuristicOptions()));
  expectValid(p, s);
}

// --- problem JSON -------------------------------------------------------------------------

TEST(LoadsJsonTest, RoundTripsDemandsCapacitiesAndPairs) {
  Problem p = pickupDeliveryProblem(2, 2, 1, 3, 9);
  auto parsed = parseProblem(problemToJson(p).dump());
  ASSERT_TRUE(std::holds_alternative<ProblemFile>(parsed)) << std::get<Invalid>(parsed).message();
  EXPECT_EQ(std::get<ProblemFile>(parsed).problem, p);

  nlohmann::json bad = problemToJson(p);
  bad["pairs"][0]["delivery"] = 99;
  auto unknown = parseProblem(bad.dump());
  ASSERT_TRUE(std::holds_alternative<Invalid>(unknown));
  EXPECT_EQ(std::get<Invalid>(unknown).field, "pairs[0].delivery");
  bad = problemToJson(p);
  bad["robots"][0]["capacity"] = "big";
  auto typed = parseProblem(bad.dump());
  ASSERT_TRUE(std::holds_alternative<Invalid>(typed));
  EXPECT_EQ(std::get<Invalid>(typed).field, "robots[0].capacity");
}

}  // namespace
}  // namespace cobot::scheduling
