// The scheduler core without CBC: service blocks, stop ordering, the checker, the heuristic,
// the booking fast path, pinned/first rules, infeasibility reasons, the problem JSON.
#include "server/scheduling/checker.h"
#include "server/scheduling/problem_json.h"
#include "server/scheduling/random_problem.h"
#include "server/scheduling/service.h"
#include "server/scheduling/solver.h"
#include "tests/scheduling/solution_checks.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <numeric>
#include <sstream>

namespace cobot::scheduling {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;

// A line of places 0..n-1, one minute apart.
TravelMatrix lineMatrix(std::size_t n) {
  TravelMatrix m;
  m.ms.assign(n, std::vector<TimeMs>(n, 0));
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) m.ms[a][b] = (a > b ? a - b : b - a) * static_cast<TimeMs>(kMinuteMs);
  }
  return m;
}

TravelFunction travelOf(const TravelMatrix& m) {
  return [&m](Location a, Location b) -> std::optional<TimeMs> { return m(a, b); };
}

Task block(TaskId id, Location at, TimeMs duration, TimeMs start, TimeMs end) {
  Task t;
  t.id = id;
  t.entry = at;
  t.exit = at;
  t.duration = duration;
  t.window_start = start;
  t.window_end = end;
  return t;
}

SolveOptions heuristicOptions(std::uint64_t seed = 1) {
  SolveOptions o;
  o.solver = SolverKind::Heuristic;
  o.seed = seed;
  o.max_iterations = 300;
  o.budget = std::chrono::milliseconds(5000);
  return o;
}

const std::vector<TaskId>& idsOn(const Solution& s, std::size_t robot, std::vector<TaskId>& out) {
  out.clear();
  for (const PlannedTask& t : s.schedule.robots.at(robot).tasks) out.push_back(t.id);
  return out;
}

// --- service times and blocks -------------------------------------------------------------

TEST(ServiceTest, DeliverObjectBlockIncludesItsOwnTravel) {
  const TravelMatrix m = lineMatrix(4);
  ServiceTimes times;
  TaskShape shape{TaskType::DeliverObject, 3, Location{1}, {}, 0, kHourMs};
  const auto b = std::get<Block>(makeBlock(shape, times, travelOf(m)));
  EXPECT_EQ(b.entry, 1u);
  EXPECT_EQ(b.exit, 3u);
  EXPECT_EQ(b.duration, 2 * times.ask + times.load + times.unload + 2 * kMinuteMs);
  shape.pickup.reset();
  EXPECT_TRUE(std::holds_alternative<std::string>(makeBlock(shape, times, travelOf(m))));
}

TEST(ServiceTest, TelepresenceFillsItsWindowOrHoldsTheDefault) {
  const TravelMatrix m = lineMatrix(2);
  ServiceTimes times;
  const TaskShape shape{TaskType::Telepresence, 1, std::nullopt, {}, 10 * kMinuteMs, 70 * kMinuteMs};
  EXPECT_EQ(std::get<Block>(makeBlock(shape, times, travelOf(m))).duration, kHourMs);
  times.telepresence_fills_window = false;
  EXPECT_EQ(std::get<Block>(makeBlock(shape, times, travelOf(m))).duration, times.telepresence);
  EXPECT_EQ(std::get<Block>(makeBlock({TaskType::DeliverMessage, 1, {}, {}, 0, kHourMs}, times, travelOf(m))).duration,
            times.ask + times.speak);
}

TEST(ServiceTest, MultiStopOrderPicksUpBeforeDroppingOff) {
  // Places on a line: the dropoff of "mug" (at 1) is nearest to the start, its pickup (at 5)
  // is far; visiting by distance alone would drop the mug before having it.
  const TravelMatrix m = lineMatrix(6);
  const std::vector<Stop> stops{{1, StopAction::Dropoff, "mug", 30},
                                {5, StopAction::Pickup, "mug", 30},
                                {2, StopAction::Pickup, "book", 30},
                                {4, StopAction::Dropoff, "book", 30}};
  const auto b = std::get<Block>(bestStopOrder(stops, travelOf(m)));
  auto pos = [&](std::size_t k) { return std::find(b.order.begin(), b.order.end(), k) - b.order.begin(); };
  ASSERT_EQ(b.order.size(), 4u);
  EXPECT_LT(pos(1), pos(0));
  EXPECT_LT(pos(2), pos(3));
  // Best: 2 (book) -> 4 (drop book) -> 5 (mug) -> 1 (drop mug): 2 + 1 + 4 minutes of travel.
  EXPECT_EQ(b.duration, 7 * kMinuteMs + 4 * 30);
  EXPECT_EQ(b.entry, 2u);
  EXPECT_EQ(b.exit, 1u);
}

TEST(ServiceTest, MultiStopOrderIsTheBestOfAllFeasiblePermutations) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Problem p = randomProblem({.locations = 8, .seed = seed});
    std::vector<Stop> stops;
    for (std::size_t k = 0; k < 6; ++k) {
      stops.push_back({static_cast<Location>((seed * 7 + k * 3) % 8),
                       k % 2 == 0 ? StopAction::Pickup : StopAction::Dropoff,
                       std::string("o").append(std::to_string(k / 2)), static_cast<TimeMs>(10 * k)});
    }
    const auto travel = travelOf(p.travel);
    const auto b = std::get<Block>(bestStopOrder(stops, travel));
    std::vector<std::size_t> order(stops.size());
    std::iota(order.begin(), order.end(), 0);
    TimeMs best = std::numeric_limits<TimeMs>::max();
    do {
      bool ok = true;
      for (std::size_t k = 0; k + 1 < order.size(); k += 2) {
        // pickup k before dropoff k+1
        ok = ok && std::find(order.begin(), order.end(), k) < std::find(order.begin(), order.end(), k + 1);
      }
      if (!ok) continue;
      TimeMs t = stops[order[0]].service;
      for (std::size_t k = 1; k < order.size(); ++k)
        t += *travel(stops[order[k - 1]].place, stops[order[k]].place) + stops[order[k]].service;
      best = std::min(best, t);
    } while (std::next_permutation(order.begin(), order.end()));
    EXPECT_EQ(b.duration, best) << "seed " << seed;
  }
}

// --- checker ----------------------------------------------------------------------------

TEST(CheckerTest, NamesEachViolation) {
  Problem p;
  p.travel = lineMatrix(3);
  p.robots = {{"r1", 0, 0, std::nullopt}, {"r2", 0, 0, std::nullopt}};
  p.tasks = {block(1, 1, kMinuteMs, 0, 10 * kMinuteMs), block(2, 2, kMinuteMs, 0, 10 * kMinuteMs),
             block(3, 2, kMinuteMs, 0, 3 * kMinuteMs)};
  p.tasks[0].robot = "r1";
  p.tasks[1].robot = "r2";
  p.tasks[1].first = true;
  Schedule s{{{"r1", {{2, 30 * kSecondMs, 90 * kSecondMs}, {1, kMinuteMs, 2 * kMinuteMs}}}, {"r2", {}}}};
  const auto v = checkSchedule(p, s);
  EXPECT_THAT(v, Contains(HasSubstr("task 2 is pinned to 'r2'")));
  EXPECT_THAT(v, Contains(HasSubstr("task 2 on 'r1' starts at 30000 ms but cannot arrive")));
  EXPECT_THAT(v, Contains(HasSubstr("task 1 on 'r1' starts at 60000 ms but cannot arrive from task 2")));
  EXPECT_THAT(v, Contains(HasSubstr("task 3 is planned 0 times")));
  Schedule late{{{"r1", {{1, 9 * kMinuteMs + 30 * kSecondMs, 10 * kMinuteMs + 30 * kSecondMs}}},
                 {"r2", {{3, 2 * kMinuteMs, 3 * kMinuteMs}, {2, 4 * kMinuteMs, 5 * kMinuteMs}}}}};
  const auto w = checkSchedule(p, late);
  EXPECT_THAT(w, Contains(HasSubstr("task 1 ends at 630000 ms, after its window end")));
  EXPECT_THAT(w, Contains(HasSubstr("task 2 must be first on 'r2'")));
}

// --- heuristic ----------------------------------------------------------------------------

TEST(HeuristicTest, RandomInstancesGiveValidSchedules) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const Problem p = randomProblem({.robots = 3, .tasks = 30, .pinned_share = 0.1, .seed = seed});
    const auto result = solve(p, heuristicOptions(seed));
    if (const auto* i = std::get_if<Infeasible>(&result)) {
      EXPECT_FALSE(i->reason.empty());
      continue;
    }
    expectValid(p, solved(result));
  }
}

TEST(HeuristicTest, SameSeedAndIterationsRepeatExactly) {
  const Problem p = randomProblem({.robots = 3, .tasks = 25, .seed = 7});
  const auto a = solved(solve(p, heuristicOptions(3)));
  const auto b = solved(solve(p, heuristicOptions(3)));
  EXPECT_EQ(a.schedule, b.schedule);
  EXPECT_EQ(a.objective, b.objective);
}

TEST(HeuristicTest, StartsEachTaskAsEarlyAsItsOrderAllows) {
  Problem p;
  p.travel = lineMatrix(3);
  p.robots = {{"r1", 0, 0, std::nullopt}};
  p.tasks = {block(1, 1, kMinuteMs, 5 * kMinuteMs, 30 * kMinuteMs), block(2, 2, kMinuteMs, 0, 30 * kMinuteMs)};
  const Solution s = solved(solve(p, heuristicOptions()));
  expectValid(p, s);
  // Going to 2 first (delay 2 min), then to 1 by its start: total delay 2 min + 1 min.
  const auto& plan = s.schedule.robots[0].tasks;
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[0], (PlannedTask{2, 2 * kMinuteMs, 3 * kMinuteMs}));
  EXPECT_EQ(plan[1], (PlannedTask{1, 5 * kMinuteMs, 6 * kMinuteMs}));
}

TEST(HeuristicTest, VehiclesThenDistanceUsesFewestRobots) {
  Problem p;
  p.travel = lineMatrix(4);
  p.robots = {{"r1", 0, 0, std::nullopt}, {"r2", 3, 0, std::nullopt}};
  for (TaskId id = 1; id <= 4; ++id) p.tasks.push_back(block(id, static_cast<Location>(id - 1), kMinuteMs, 0, kHourMs));
  p.objective = Objective::cobot();
  std::vector<TaskId> ids;
  const Solution cobot = solved(solve(p, heuristicOptions()));
  expectValid(p, cobot);
  EXPECT_FALSE(cobot.schedule.robots[0].tasks.empty());
  EXPECT_FALSE(cobot.schedule.robots[1].tasks.empty());
  p.objective = Objective::vehiclesThenDistance();
  const Solution fleet = solved(solve(p, heuristicOptions()));
  expectValid(p, fleet);
  const std::size_t used =
      (fleet.schedule.robots[0].tasks.empty() ? 0 : 1) + (fleet.schedule.robots[1].tasks.empty() ? 0 : 1);
  EXPECT_EQ(used, 1u);
}

// --- pinned and first rules ---------------------------------------------------------------

TEST(RulesTest, NowTaskGoesFirstOnItsRobotAndCarriedTaskStaysFirst) {
  Problem p;
  p.travel = lineMatrix(6);
  p.robots = {{"r1", 0, 0, std::nullopt}, {"r2", 5, 0, std::nullopt}};
  // A cheap task right where r1 is, and a "now" task far away pinned first on r1.
  p.tasks = {block(1, 0, kMinuteMs, 0, kHourMs), block(2, 5, kMinuteMs, 0, kHourMs),
             block(3, 4, kMinuteMs, 0, kHourMs)};
  p.tasks[1].robot = "r1";
  p.tasks[1].first = true;
  // r2 carries an object: its delivery (to 1) must finish before anything else.
  Task carried = block(4, 5, 2 * kMinuteMs, 0, kHourMs);
  carried.exit = 1;
  carried.robot = "r2";
  carried.first = true;
  p.tasks.push_back(carried);
  for (SolverKind kind : {SolverKind::Heuristic, SolverKind::BruteForce}) {
    SolveOptions o = heuristicOptions();
    o.solver = kind;
    const Solution s = solved(solve(p, o));
    expectValid(p, s);
    std::vector<TaskId> ids;
    EXPECT_EQ(idsOn(s, 0, ids).front(), 2) << toString(kind);
    EXPECT_EQ(idsOn(s, 1, ids).front(), 4) << toString(kind);
  }
}

TEST(RulesTest, TwoFirstTasksOnOneRobotAreInvalid) {
  Problem p;
  p.travel = lineMatrix(2);
  p.robots = {{"r1", 0, 0, std::nullopt}};
  p.tasks = {block(1, 1, 1, 0, kHourMs), block(2, 1, 1, 0, kHourMs)};
  for (Task& t : p.tasks) {
    t.robot = "r1";
    t.first = true;
  }
  const auto result = solve(p);
  ASSERT_TRUE(std::holds_alternative<Invalid>(result));
  EXPECT_EQ(std::get<Invalid>(result).field, "tasks[1].first");
  p.tasks[1].first = false;
  p.tasks[1].robot = "r7";
  EXPECT_EQ(std::get<Invalid>(solve(p)).field, "tasks[1].robot");
}

// --- infeasibility --------------------------------------------------------------------------

// One robot at 0; task 1 at place 1 fills [1 min, 9 min]; a new task 2 at place 2 asks for
// [0, 10 min] with 5 minutes of service.
Problem conflict() {
  Problem p;
  p.travel = lineMatrix(3);
  p.robots = {{"r1", 0, 0, std::nullopt}};
  p.tasks = {block(1, 1, 8 * kMinuteMs, kMinuteMs, 9 * kMinuteMs), block(2, 2, 5 * kMinuteMs, 0, 10 * kMinuteMs)};
  p.new_task = 2;
  return p;
}

TEST(InfeasibleTest, ConflictNamesBothTasksAndTheEarliestFit) {
  const Problem p = conflict();
  for (SolverKind kind : {SolverKind::Heuristic, SolverKind::Auto, SolverKind::BruteForce}) {
    SolveOptions o = heuristicOptions();
    o.solver = kind;
    const auto result = solve(p, o);
    ASSERT_TRUE(std::holds_alternative<Infeasible>(result)) << toString(kind);
    const Infeasible& i = std::get<Infeasible>(result);
    if (kind == SolverKind::BruteForce) continue;  // brute force does not explain
    EXPECT_TRUE(i.proven);
    EXPECT_EQ(i.tasks, (std::vector<TaskId>{2, 1}));
    EXPECT_THAT(i.reason, HasSubstr("task 2"));
    EXPECT_THAT(i.reason, HasSubstr("task 1"));
    // After task 1 (ends at 9 min) and a minute's travel from place 1 to 2.
    EXPECT_EQ(i.earliest_start, 10 * kMinuteMs);
  }
}

TEST(InfeasibleTest, ReasonsCallATaskByItsNameWhenItHasOne) {
  Problem p = conflict();
  p.tasks[1].name = "the new booking";
  const Infeasible i = std::get<Infeasible>(solve(p, heuristicOptions()));
  EXPECT_THAT(i.reason, HasSubstr("the new booking"));
  EXPECT_THAT(i.reason, HasSubstr("task 1"));
  EXPECT_THAT(i.reason, ::testing::Not(HasSubstr("task 2")));
  EXPECT_EQ(i.tasks, (std::vector<TaskId>{2, 1})) << "the ids stay the ids";
}

TEST(InfeasibleTest, BookingFastPathReportsTheTasksInTheWay) {
  Problem p = conflict();
  p.robots.push_back({"r2", 2, 0, std::nullopt});
  p.tasks[0].robot = "r1";
  Task busy = block(3, 2, 9 * kMinuteMs, 0, 12 * kMinuteMs);
  busy.robot = "r2";
  p.tasks.push_back(busy);
  const Schedule current{{{"r1", {{1, kMinuteMs, 9 * kMinuteMs}}}, {"r2", {{3, 0, 9 * kMinuteMs}}}}};
  const auto result = insertTask(p, current, 2, heuristicOptions());
  ASSERT_TRUE(std::holds_alternative<Infeasible>(result));
  const Infeasible& i = std::get<Infeasible>(result);
  EXPECT_EQ(i.tasks.front(), 2);
  EXPECT_THAT(i.tasks, Contains(1));
  EXPECT_THAT(i.tasks, Contains(3));
  EXPECT_THAT(i.reason, HasSubstr("'r2' is busy with task 3"));
  // r2 is at place 2 when task 3 ends at 9 min.
  EXPECT_EQ(i.earliest_start, 9 * kMinuteMs);
  // Booked at that time it fits.
  p.tasks[1].window_start = *i.earliest_start;
  p.tasks[1].window_end = *i.earliest_start + 10 * kMinuteMs;
  expectValid(p, solved(insertTask(p, current, 2, heuristicOptions())));
}

TEST(InfeasibleTest, WindowShorterThanServiceIsNamed) {
  Problem p = conflict();
  p.tasks[1].window_end = 4 * kMinuteMs;
  const Infeasible i = std::get<Infeasible>(solve(p, heuristicOptions()));
  EXPECT_THAT(i.reason, HasSubstr("shorter than its service time of 300 s"));
  EXPECT_EQ(i.tasks, (std::vector<TaskId>{2}));
  EXPECT_FALSE(i.earliest_start);
}

TEST(InfeasibleTest, UnreachableInTimeSuggestsALaterStart) {
  Problem p;
  p.travel = lineMatrix(11);
  p.robots = {{"r1", 0, 0, std::nullopt}};
  p.tasks = {block(1, 10, kMinuteMs, 0, 5 * kMinuteMs)};
  const Infeasible i = std::get<Infeasible>(solve(p, heuristicOptions()));
  EXPECT_THAT(i.reason, HasSubstr("even alone"));
  EXPECT_EQ(i.earliest_start, 10 * kMinuteMs);
}

// --- booking fast path ----------------------------------------------------------------------

TEST(InsertTest, NewBookingKeepsTheCurrentOrders) {
  const Problem all = randomProblem({.robots = 4, .tasks = 40, .max_slack = 2 * kHourMs, .seed = 11});
  Problem before = all;
  before.tasks.pop_back();
  const Solution current = solved(solve(before, heuristicOptions()));
  const auto result = insertTask(all, current.schedule, all.tasks.back().id, heuristicOptions());
  const Solution& after = solved(result);
  EXPECT_EQ(after.solver, "insertion");
  expectValid(all, after);
  for (std::size_t r = 0; r < all.robots.size(); ++r) {
    std::vector<TaskId> was, now;
    idsOn(current, r, was);
    idsOn(after, r, now);
    std::erase(now, all.tasks.back().id);
    EXPECT_EQ(was, now);
  }
}

// --- problem JSON ----------------------------------------------------------------------------

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ProblemJsonTest, ExampleFileSolves) {
  const std::string text = readFile(std::string(COBOT_SOURCE_DIR) + "/server/scheduling/examples/office.json");
  ASSERT_FALSE(text.empty());
  const auto parsed = parseProblem(text);
  ASSERT_TRUE(std::holds_alternative<ProblemFile>(parsed)) << std::get<Invalid>(parsed).message();
  const nlohmann::json result = solveProblemFile(text);
  ASSERT_EQ(result["status"], "solved") << result.dump(2);
  EXPECT_TRUE(result["proven_optimal"].get<bool>());
  // The MultiObjectDeliver reports the stop order the core chose.
  bool has_order = false;
  for (const auto& robot : result["robots"]) {
    for (const auto& task : robot["tasks"]) has_order = has_order || task.contains("stop_order");
  }
  EXPECT_TRUE(has_order);
}

TEST(ProblemJsonTest, RoundTripsAProblem) {
  Problem p = randomProblem({.robots = 2, .tasks = 6, .pinned_share = 0.5, .seed = 3});
  p.robots[1].end_location = 2;
  p.robots[1].end_by = 5 * kHourMs;
  p.tasks[0].first = true;
  p.tasks[0].robot = "cobot1";
  p.tasks[2].stop_order = {1, 0};
  p.travel.ms[0][1] = kNoPath;
  p.new_task = 4;
  const auto back = parseProblem(problemToJson(p).dump());
  ASSERT_TRUE(std::holds_alternative<ProblemFile>(back)) << std::get<Invalid>(back).message();
  EXPECT_EQ(std::get<ProblemFile>(back).problem, p);
}

TEST(ProblemJsonTest, ErrorsNameTheField) {
  const std::string base = R"({"travel": [[0, 1000], [1000, 0]], "locations": ["dock", "lab"],
    "robots": [{"id": "r1", "location": "dock"}], "tasks": [TASK]})";
  auto field = [&](const std::string& task) {
    std::string text = base;
    text.replace(text.find("TASK"), 4, task);
    const auto parsed = parseProblem(text);
    return std::holds_alternative<Invalid>(parsed) ? std::get<Invalid>(parsed).message() : std::string("parsed");
  };
  EXPECT_EQ(field(R"({"id": 1, "entry": 1, "exit": 1, "duration": 5, "window": [5]})"),
            "tasks[0].window: expected [start, end] in ms");
  EXPECT_EQ(field(R"({"id": 1, "type": "goto", "to": "kitchen", "window": [0, 9000]})"),
            "tasks[0].to: unknown location 'kitchen'");
  EXPECT_EQ(field(R"({"id": 1, "type": "goto", "to": "lab", "window": [0, 9000], "colour": 1})"),
            "tasks[0].colour: unknown key");
  EXPECT_EQ(field(R"({"id": 1, "type": "goto", "to": "lab", "window": [0, 90000], "robot": "r2"})"),
            "tasks[0].robot: unknown robot 'r2'");
  EXPECT_EQ(field(R"({"id": 1, "type": "deliver", "to": "lab", "window": [0, 90000]})"),
            "tasks[0].type: a DeliverObject needs a pickup place");
  EXPECT_EQ(field(R"({"id": 1, "type": "deliver", "from": "dock", "to": "lab", "window": [0, 900000]})"), "parsed");
  EXPECT_THAT(field("{"), HasSubstr("(file): not JSON"));
  const nlohmann::json invalid = solveProblemFile("{}");
  EXPECT_EQ(invalid["status"], "invalid");
  EXPECT_EQ(invalid["field"], "travel");
}

}  // namespace
}  // namespace cobot::scheduling

namespace cobot::scheduling {
namespace {

// The brute force honours its budget and its size: an expired budget or the stop flag ends the
// search at once with an unproven answer, and more robots than it can enumerate are refused.
TEST(BruteForce, StopsAtItsBudgetAndRefusesTooManyRobots) {
  const Problem p = randomProblem({.robots = 3, .tasks = 8, .locations = 12, .seed = 7});
  SolveOptions o;
  o.solver = SolverKind::BruteForce;
  o.budget = std::chrono::milliseconds(0);  // expired before it starts
  const auto none = solve(p, o);
  ASSERT_TRUE(std::holds_alternative<Infeasible>(none));
  EXPECT_FALSE(std::get<Infeasible>(none).proven);
  EXPECT_THAT(std::get<Infeasible>(none).reason, ::testing::StartsWith("no schedule found within the budget"));

  const std::atomic<bool> stop{true};
  o.budget = std::chrono::hours(1);
  o.stop = &stop;
  const auto stopped = solve(p, o);
  if (const auto* s = std::get_if<Solution>(&stopped)) EXPECT_FALSE(s->proven_optimal);
  if (const auto* i = std::get_if<Infeasible>(&stopped)) EXPECT_FALSE(i->proven);

  o.stop = nullptr;
  const Problem wide = randomProblem({.robots = 5, .tasks = 3, .locations = 12, .seed = 7});
  const auto refused = solve(wide, o);
  ASSERT_TRUE(std::holds_alternative<Invalid>(refused));
  EXPECT_EQ(std::get<Invalid>(refused).field, "robots");
  EXPECT_THAT(std::get<Invalid>(refused).reason, HasSubstr("at most 4 robots"));

  // Within its size and budget it still proves its answer.
  const Problem small = randomProblem({.robots = 2, .tasks = 4, .locations = 8, .seed = 3});
  const auto proven = solve(small, o);
  if (const auto* s = std::get_if<Solution>(&proven)) EXPECT_TRUE(s->proven_optimal);
  if (const auto* i = std::get_if<Infeasible>(&proven)) EXPECT_TRUE(i->proven);
}

// Times and durations are bounded so that the solvers' sums cannot overflow.
TEST(ProblemValidation, TimesOutOfRangeAreInvalidAndNamed) {
  const Problem base = randomProblem({.robots = 1, .tasks = 2, .locations = 4, .seed = 1});
  ASSERT_EQ(validateProblem(base), std::nullopt);
  constexpr TimeMs kMax = std::numeric_limits<TimeMs>::max();
  auto expectInvalid = [](const Problem& p, const std::string& field) {
    const auto invalid = validateProblem(p);
    ASSERT_TRUE(invalid) << field;
    EXPECT_EQ(invalid->field, field);
    EXPECT_THAT(invalid->reason, HasSubstr("out of range"));
  };
  Problem p = base;
  p.now = -1;
  expectInvalid(p, "now");
  p = base;
  p.tasks[0].window_end = kMax;
  expectInvalid(p, "tasks[0].window");
  p = base;
  p.tasks[1].duration = kMax / 2;
  expectInvalid(p, "tasks[1].duration");
  p = base;
  p.robots[0].available_at = kMax - 1;
  expectInvalid(p, "robots[0].available_at");
  p = base;
  p.travel.ms[0][1] = kMax - 1;  // kMax itself is "no path"
  expectInvalid(p, "travel[0][1]");
  p = base;
  p.tasks[0].demand = std::numeric_limits<std::int64_t>::min();
  EXPECT_EQ(validateProblem(p)->field, "tasks[0].demand");
  p = base;
  p.tasks[0].priority = 1e300;
  EXPECT_EQ(validateProblem(p)->field, "tasks[0].priority");
}

}  // namespace
}  // namespace cobot::scheduling
