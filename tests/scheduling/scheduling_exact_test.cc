// The exact solvers against each other on small seeded instances: the MIP (CBC) and the
// one-robot dynamic program match the brute-force optimum and are never worse than the
// heuristic; the dynamic program matches the MIP where brute force cannot go; infeasibility
// agrees.
#include "server/scheduling/checker.h"
#include "server/scheduling/random_problem.h"
#include "server/scheduling/solver.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cobot::scheduling {
namespace {

struct Size {
  std::size_t robots;
  std::size_t tasks;
  double pinned_share;
  bool depot;  // robots return to where they started (Solomon-style)
};

class ExactTest : public ::testing::TestWithParam<Size> {};

SolveOptions optionsFor(SolverKind kind, std::uint64_t seed) {
  SolveOptions o;
  o.solver = kind;
  o.seed = seed;
  // The MIP gets a plain insertion + local search warm start, so it has to prove, not inherit.
  o.max_iterations = kind == SolverKind::Mip ? 0 : 200;
  o.budget = std::chrono::milliseconds(20000);
  return o;
}

TEST_P(ExactTest, MipMatchesBruteForceAndBeatsOrTiesHeuristic) {
  const Size size = GetParam();
  int solved = 0, infeasible = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Problem p = randomProblem({.robots = size.robots,
                               .tasks = size.tasks,
                               .locations = 12,
                               .horizon = 40 * kMinuteMs,
                               .min_slack = 2 * kMinuteMs,
                               .max_slack = 25 * kMinuteMs,
                               .pinned_share = size.pinned_share,
                               .seed = seed * 101 + size.tasks});
    if (size.depot) {
      for (Robot& r : p.robots) {
        r.end_location = r.location;
        r.end_by = 3 * kHourMs;
      }
      p.objective = Objective::vehiclesThenDistance(1e6);
    }
    const auto brute = solve(p, optionsFor(SolverKind::BruteForce, seed));
    const auto mip = solve(p, optionsFor(SolverKind::Mip, seed));
    const auto heuristic = solve(p, optionsFor(SolverKind::Heuristic, seed));
    if (std::holds_alternative<Infeasible>(brute)) {
      ++infeasible;
      EXPECT_TRUE(std::holds_alternative<Infeasible>(mip)) << "seed " << seed;
      EXPECT_TRUE(std::holds_alternative<Infeasible>(heuristic)) << "seed " << seed;
      if (const auto* i = std::get_if<Infeasible>(&mip)) {
        EXPECT_TRUE(i->proven) << i->reason;
        EXPECT_FALSE(i->reason.empty());
        EXPECT_FALSE(i->tasks.empty());
      }
      continue;
    }
    ++solved;
    const Solution& optimum = std::get<Solution>(brute);
    ASSERT_TRUE(std::holds_alternative<Solution>(mip)) << "seed " << seed << ": " << std::get<Infeasible>(mip).reason;
    const Solution& exact = std::get<Solution>(mip);
    EXPECT_TRUE(exact.proven_optimal) << "seed " << seed;
    EXPECT_EQ(exact.solver, "mip");
    const double tolerance = 1e-6 * std::max(1.0, std::abs(optimum.objective));
    EXPECT_NEAR(exact.objective, optimum.objective, tolerance) << "seed " << seed;
    for (const Solution* s : {&optimum, &exact}) {
      EXPECT_TRUE(checkSchedule(p, s->schedule).empty()) << "seed " << seed << " " << s->solver;
      EXPECT_NEAR(objectiveOf(p, s->schedule), s->objective, tolerance);
    }
    ASSERT_TRUE(std::holds_alternative<Solution>(heuristic)) << "seed " << seed;
    const Solution& h = std::get<Solution>(heuristic);
    EXPECT_TRUE(checkSchedule(p, h.schedule).empty());
    EXPECT_LE(exact.objective, h.objective + tolerance) << "seed " << seed;
    EXPECT_GE(h.objective, optimum.objective - tolerance) << "seed " << seed;
  }
  // The generator is meant to give mostly feasible instances; a few infeasible ones are fine.
  EXPECT_GE(solved, 4) << infeasible << " infeasible";
}

INSTANTIATE_TEST_SUITE_P(Sizes, ExactTest,
                         ::testing::Values(Size{1, 7, 0.0, false}, Size{2, 6, 0.0, false}, Size{2, 6, 0.4, false},
                                           Size{3, 5, 0.3, false}, Size{2, 6, 0.0, true}),
                         [](const auto& info) {
                           const Size& s = info.param;
                           return std::to_string(s.robots) + "robots" + std::to_string(s.tasks) + "tasks" +
                                  (s.pinned_share > 0 ? "Pinned" : "") + (s.depot ? "Depot" : "");
                         });

Problem oneRobot(std::size_t tasks, std::uint64_t seed, TimeMs max_slack = 25 * kMinuteMs) {
  return randomProblem({.robots = 1,
                        .tasks = tasks,
                        .locations = 12,
                        .horizon = 40 * kMinuteMs,
                        .min_slack = 2 * kMinuteMs,
                        .max_slack = max_slack,
                        .seed = seed});
}

void expectSameOptimum(const Problem& p, const SolveResult& reference, const SolveResult& dp, const std::string& what) {
  ASSERT_EQ(std::holds_alternative<Infeasible>(reference), std::holds_alternative<Infeasible>(dp)) << what;
  if (const auto* i = std::get_if<Infeasible>(&dp)) {
    EXPECT_TRUE(i->proven) << what;
    EXPECT_FALSE(i->reason.empty()) << what;
    return;
  }
  ASSERT_TRUE(std::holds_alternative<Solution>(dp)) << what;
  const Solution& best = std::get<Solution>(reference);
  const Solution& d = std::get<Solution>(dp);
  EXPECT_TRUE(d.proven_optimal) << what;
  EXPECT_EQ(d.solver, "dp") << what;
  const double tolerance = 1e-6 * std::max(1.0, std::abs(best.objective));
  EXPECT_NEAR(d.objective, best.objective, tolerance) << what;
  EXPECT_TRUE(checkSchedule(p, d.schedule).empty()) << what;
  EXPECT_NEAR(objectiveOf(p, d.schedule), d.objective, tolerance) << what;
}

TEST(DynamicProgram, MatchesBruteForceWithWindowsDepotsAndAFirstTask) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    Problem p = oneRobot(8, seed * 13);
    if (seed % 3 == 1) {
      p.robots[0].end_location = p.robots[0].location;
      p.robots[0].end_by = 2 * kHourMs;
      p.objective = Objective::vehiclesThenDistance(1e6);
    }
    if (seed % 3 == 2) {
      p.tasks[3].robot = p.robots[0].id;
      p.tasks[3].first = true;
    }
    expectSameOptimum(p, solve(p, optionsFor(SolverKind::BruteForce, seed)), solve(p, optionsFor(SolverKind::Dp, seed)),
                      "seed " + std::to_string(seed));
  }
}

TEST(DynamicProgram, MatchesTheProvenMipBeyondBruteForce) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Problem p = oneRobot(13, seed * 7);
    const auto mip = solve(p, optionsFor(SolverKind::Mip, seed));
    if (const auto* s = std::get_if<Solution>(&mip)) {
      ASSERT_TRUE(s->proven_optimal) << "seed " << seed;
    }
    expectSameOptimum(p, mip, solve(p, optionsFor(SolverKind::Dp, seed)), "seed " + std::to_string(seed));
  }
}

TEST(DynamicProgram, AutoProvesOneRobotWithTwentyTasks) {
  const Problem p = randomProblem(sizedOfficeInstance(1, 20, 3));
  SolveOptions o;
  o.budget = std::chrono::milliseconds(60000);
  const auto result = solve(p, o);
  ASSERT_TRUE(std::holds_alternative<Solution>(result));
  const Solution& s = std::get<Solution>(result);
  EXPECT_EQ(s.solver, "dp");
  EXPECT_TRUE(s.proven_optimal);
  EXPECT_TRUE(checkSchedule(p, s.schedule).empty());
  o.solver = SolverKind::Heuristic;
  const auto h = solve(p, o);
  ASSERT_TRUE(std::holds_alternative<Solution>(h));
  EXPECT_LE(s.objective, std::get<Solution>(h).objective + 1e-6 * std::max(1.0, s.objective));
}

TEST(DynamicProgram, RefusesMoreThanOneRobot) {
  const Problem p = randomProblem({.robots = 2, .tasks = 4, .seed = 1});
  const auto result = solve(p, optionsFor(SolverKind::Dp, 1));
  ASSERT_TRUE(std::holds_alternative<Invalid>(result));
  EXPECT_EQ(std::get<Invalid>(result).field, "robots");
}

TEST(ExactTest, MipProvesADeadlineConflictInfeasible) {
  Problem p = randomProblem({.robots = 1, .tasks = 6, .locations = 8, .seed = 5});
  // Every task at once, each with little slack: no order fits all of them.
  for (Task& t : p.tasks) {
    t.window_start = 0;
    t.window_end = t.duration + 4 * kMinuteMs;
  }
  const auto mip = solve(p, optionsFor(SolverKind::Mip, 1));
  ASSERT_TRUE(std::holds_alternative<Infeasible>(mip));
  const Infeasible& i = std::get<Infeasible>(mip);
  EXPECT_TRUE(i.proven);
  EXPECT_GE(i.tasks.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<Infeasible>(solve(p, optionsFor(SolverKind::BruteForce, 1))));
  const auto dp = solve(p, optionsFor(SolverKind::Dp, 1));
  ASSERT_TRUE(std::holds_alternative<Infeasible>(dp));
  EXPECT_TRUE(std::get<Infeasible>(dp).proven);
}

}  // namespace
}  // namespace cobot::scheduling
