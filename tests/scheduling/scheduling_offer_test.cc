// The offer of an infeasible answer (Infeasible::earliest_start) against the exhaustive search:
// on seeded random small problems (1-3 robots, 2-7 tasks, the last one the booking being tried,
// only problems that are feasible without it and infeasible with it), every offer, taken, is
// feasible (brute force) and solved again by the scheduler itself, and where the offer is said
// to be the earliest on the candidate grid, no earlier candidate is feasible (brute force). Both
// entries: solve() (cobotctl solve) and insertTask() (a booking, from
// the plan of the others). Plus the offer's cases one by one: a second conflict behind the
// first, the budget, and no offer when the others do not fit either.
#include "server/scheduling/random_problem.h"
#include "server/scheduling/solver.h"
#include "tests/scheduling/solution_checks.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <iostream>
#include <string>

namespace cobot::scheduling {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using ::testing::StartsWith;

Problem movedTo(Problem p, TaskId id, TimeMs start) {
  Task& t = p.tasks[*findTask(p, id)];
  t.window_end = start + (t.window_end - t.window_start);
  t.window_start = start;
  return p;
}

bool bruteFeasible(const Problem& p) {
  SolveOptions o;
  o.solver = SolverKind::BruteForce;
  o.offer_budget = std::chrono::milliseconds(0);
  return std::holds_alternative<Solution>(solve(p, o));
}

SolveOptions exactOptions() {
  SolveOptions o;
  o.seed = 7;
  o.max_iterations = 200;
  o.budget = std::chrono::milliseconds(5000);
  // Large enough never to cut the search on these sizes: the test is deterministic.
  o.offer_budget = std::chrono::milliseconds(20000);
  return o;
}

// 1-3 robots, 2-7 tasks, tight windows over a short horizon (conflicts are common), pins on
// every third problem, and on every fourth the robots go back to where they started by the end
// of the horizon and five minutes (so that sometimes nothing later fits).
Problem smallProblem(std::uint64_t seed) {
  const std::size_t robots = 1 + seed % 3;
  const std::size_t tasks = 2 + (seed / 3) % 6;
  const TimeMs horizon = static_cast<TimeMs>(tasks / robots + 1) * 2 * kMinuteMs;
  Problem p = randomProblem({.robots = robots,
                             .tasks = tasks,
                             .locations = 8,
                             .horizon = horizon,
                             .min_slack = 0,
                             .max_slack = 5 * kMinuteMs,
                             .pinned_share = seed % 3 == 0 ? 0.3 : 0.0,
                             .seed = seed});
  if (seed % 4 == 1) {
    for (Robot& r : p.robots) {
      r.end_location = r.location;
      r.end_by = horizon + 5 * kMinuteMs;
    }
  }
  p.new_task = p.tasks.back().id;
  return p;
}

struct Tally {
  int refusals = 0;
  int offers = 0;
  int feasible_when_taken = 0;
  int proven = 0;
  int earlier_candidates_checked = 0;
  int no_offer = 0;
  int grid_points_checked_without_offer = 0;
};

// The checks of one infeasible answer for the booking `id` of `p`; `grid` is the candidate grid
// the test knows of (a part of the one the search used).
void checkOffer(const Problem& p, TaskId id, const Infeasible& answer, const std::vector<TimeMs>& grid,
                const std::function<bool(const Problem&)>& scheduler_solves, Tally& tally, const std::string& what) {
  const Task& task = p.tasks[*findTask(p, id)];
  if (!answer.earliest_start) {
    ++tally.no_offer;
    EXPECT_FALSE(answer.no_offer.empty()) << what;
    EXPECT_FALSE(answer.earliest_proven) << what;
    // "No start on the grid fits" is checked point by point.
    if (answer.no_offer.starts_with("no start on the candidate grid")) {
      for (TimeMs t : grid) {
        ++tally.grid_points_checked_without_offer;
        EXPECT_FALSE(bruteFeasible(movedTo(p, id, t))) << what << ": the grid point " << t << " fits";
      }
    } else {
      ADD_FAILURE() << what << ": no offer on a small problem, and not because nothing fits: " << answer.no_offer;
    }
    return;
  }
  ++tally.offers;
  const TimeMs offer = *answer.earliest_start;
  EXPECT_GT(offer, task.window_start) << what;
  EXPECT_TRUE(answer.no_offer.empty()) << what;
  const Problem moved = movedTo(p, id, offer);
  const bool feasible = bruteFeasible(moved);
  EXPECT_TRUE(feasible) << what << ": the offer " << offer << " does not fit (" << answer.reason << ")";
  if (feasible) ++tally.feasible_when_taken;
  EXPECT_TRUE(scheduler_solves(moved)) << what << ": the scheduler refuses its own offer " << offer;
  if (!answer.earliest_proven) return;
  ++tally.proven;
  EXPECT_THAT(answer.reason, HasSubstr("the earliest start that fits is")) << what;
  for (TimeMs t : grid) {
    if (t >= offer) break;
    ++tally.earlier_candidates_checked;
    EXPECT_FALSE(bruteFeasible(movedTo(p, id, t))) << what << ": the earlier candidate " << t << " fits too";
  }
}

TEST(OfferPropertyTest, EveryOfferFitsAndNoEarlierCandidateDoes) {
  Tally solved, booked;
  for (std::uint64_t seed = 1; seed <= 2000; ++seed) {
    const Problem p = smallProblem(seed);
    const TaskId id = *p.new_task;
    Problem others = p;
    others.tasks.pop_back();
    others.new_task.reset();
    SolveOptions brute;
    brute.solver = SolverKind::BruteForce;
    const auto others_solved = solve(others, brute);
    if (!std::holds_alternative<Solution>(others_solved) || bruteFeasible(p)) continue;
    const std::string what = "seed " + std::to_string(seed);

    // solve(): as `cobotctl solve` gets it.
    const SolveOptions options = exactOptions();
    const auto result = solve(p, options);
    ASSERT_TRUE(std::holds_alternative<Infeasible>(result)) << what;
    ++solved.refusals;
    checkOffer(
        p, id, std::get<Infeasible>(result), offerCandidates(p, id),
        [&](const Problem& moved) { return std::holds_alternative<Solution>(solve(moved, options)); }, solved, what);

    // insertTask(): as a booking gets it, the others planned (their optimum).
    const Schedule current = std::get<Solution>(others_solved).schedule;
    const auto refused = insertTask(p, current, id, options);
    ASSERT_TRUE(std::holds_alternative<Infeasible>(refused)) << what;
    ++booked.refusals;
    const Infeasible& answer = std::get<Infeasible>(refused);
    EXPECT_TRUE(answer.proven) << what << ": a small refusal is decided exactly";
    checkOffer(
        p, id, answer, offerCandidates(p, id, &current),
        [&](const Problem& moved) {
          const auto again = insertTask(moved, current, id, options);
          if (const auto* s = std::get_if<Solution>(&again)) expectValid(moved, *s);
          return std::holds_alternative<Solution>(again);
        },
        booked, what + " (booking)");
  }
  for (const auto& [tally, name] : {std::pair<const Tally*, const char*>{&solved, "solve"}, {&booked, "insertTask"}}) {
    std::cout << name << ": " << tally->refusals << " refusals, " << tally->offers << " offers, "
              << tally->feasible_when_taken << " feasible when taken, " << tally->proven
              << " proven the earliest on the grid (" << tally->earlier_candidates_checked
              << " earlier candidates checked infeasible), " << tally->no_offer << " without an offer ("
              << tally->grid_points_checked_without_offer << " candidates checked infeasible)\n";
    // Enough cases that the property says something, and on problems this small every offer is
    // decided by the exact checks.
    EXPECT_GE(tally->offers, 50) << name;
    EXPECT_EQ(tally->feasible_when_taken, tally->offers) << name;
    EXPECT_EQ(tally->proven, tally->offers) << name;
  }
}

// --- the cases one by one ----------------------------------------------------------------------

Task block(TaskId id, Location at, TimeMs duration, TimeMs start, TimeMs end) {
  Task t;
  t.id = id;
  t.entry = t.exit = at;
  t.duration = duration;
  t.window_start = start;
  t.window_end = end;
  return t;
}

// One robot, everything at place 1 (a minute from its start at 0): task 1 fills [10, 10:20] of
// [10, 10:30] min, task 2 exactly [10:30, 10:50]; booking 3 asks for 20 s in [10, 10:30], which
// task 1 holds. Right after task 1 (10:20) it would run into task 2; the first start that fits
// is after task 2, 10:50.
constexpr TimeMs kS = kSecondMs;
Problem secondConflict() {
  Problem p;
  p.travel.ms = {{0, kMinuteMs}, {kMinuteMs, 0}};
  p.robots = {{"r1", 0, 0, std::nullopt}};
  const TimeMs t0 = 10 * kMinuteMs;
  p.tasks = {block(1, 1, 20 * kS, t0, t0 + 30 * kS), block(2, 1, 20 * kS, t0 + 30 * kS, t0 + 50 * kS),
             block(3, 1, 20 * kS, t0, t0 + 30 * kS)};
  p.new_task = 3;
  return p;
}

TEST(OfferTest, AStartRightAfterTheConflictThatRunsIntoTheNextTaskIsNotOffered) {
  const Problem p = secondConflict();
  const TimeMs t0 = 10 * kMinuteMs;
  EXPECT_THAT(offerCandidates(p, 3), ::testing::Contains(t0 + 20 * kS));
  for (SolverKind kind : {SolverKind::Auto, SolverKind::Heuristic, SolverKind::Dp, SolverKind::BruteForce}) {
    SolveOptions o = exactOptions();
    o.solver = kind;
    const Infeasible i = std::get<Infeasible>(solve(p, o));
    EXPECT_EQ(i.earliest_start, t0 + 50 * kS) << toString(kind) << ": " << i.reason;
    EXPECT_TRUE(i.earliest_proven) << toString(kind);
    EXPECT_THAT(i.reason, HasSubstr("the earliest start that fits is 1970-01-01T00:10:50Z")) << toString(kind);
  }
  const Schedule current{{{"r1", {{1, t0, t0 + 20 * kS}, {2, t0 + 30 * kS, t0 + 50 * kS}}}}};
  const Infeasible i = std::get<Infeasible>(insertTask(p, current, 3, exactOptions()));
  EXPECT_EQ(i.earliest_start, t0 + 50 * kS) << i.reason;
  EXPECT_TRUE(i.earliest_proven);
  expectValid(movedTo(p, 3, *i.earliest_start), solved(insertTask(movedTo(p, 3, *i.earliest_start), current, 3)));
}

TEST(OfferTest, ANoOfferBudgetMakesNoOffer) {
  SolveOptions o = exactOptions();
  o.offer_budget = std::chrono::milliseconds(0);
  const Infeasible i = std::get<Infeasible>(solve(secondConflict(), o));
  EXPECT_FALSE(i.earliest_start);
  EXPECT_THAT(i.no_offer, IsEmpty());
  EXPECT_THAT(i.reason, Not(HasSubstr("earliest")));
}

TEST(OfferTest, ASearchCutShortSaysSoAndOffersNothingUnchecked) {
  SolveOptions o = exactOptions();
  o.offer_candidates = 1;  // only 10:20, which does not fit
  const Infeasible i = std::get<Infeasible>(solve(secondConflict(), o));
  EXPECT_FALSE(i.earliest_start);
  EXPECT_THAT(i.no_offer, StartsWith("no start found to fit within the search's budget (1 of "));
  EXPECT_THAT(i.reason, HasSubstr(i.no_offer));
}

TEST(OfferTest, WhenTheOthersDoNotFitEitherThereIsNoOffer) {
  Problem p = secondConflict();
  p.tasks[1].window_start = p.tasks[0].window_start;  // task 2 now collides with task 1
  p.tasks[1].window_end = p.tasks[0].window_end;
  const Infeasible i = std::get<Infeasible>(solve(p, exactOptions()));
  EXPECT_FALSE(i.earliest_start);
  EXPECT_EQ(i.no_offer, "the other tasks do not fit together even without task 3");
}

TEST(OfferTest, NothingLaterFitsBeforeAnEndOfDay) {
  Problem p = secondConflict();
  p.robots[0].end_location = 0;
  p.robots[0].end_by = 12 * kMinuteMs;  // back at 0 by 12 min: no room after task 2 (10:50 + 20 s + 1 min)
  const Infeasible i = std::get<Infeasible>(solve(p, exactOptions()));
  EXPECT_FALSE(i.earliest_start) << i.reason;
  EXPECT_THAT(i.no_offer, StartsWith("no start on the candidate grid up to ")) << i.no_offer;
  for (TimeMs t : offerCandidates(p, 3)) EXPECT_FALSE(bruteFeasible(movedTo(p, 3, t))) << t;
}

}  // namespace
}  // namespace cobot::scheduling
