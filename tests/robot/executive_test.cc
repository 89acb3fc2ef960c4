// The executive on a small floor with a fake body that drives straight to each goal: the
// actions of every task type, preemption and resumption, cancellation, ask timeouts, failures.
#include "robot/executive/executive.h"

#include <gtest/gtest.h>

#include <limits>

#include <algorithm>
#include <functional>

namespace cobot::executive {
namespace {

std::vector<Segment> box(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}}, {{x1, y0}, {x1, y1}}, {{x1, y1}, {x0, y1}}, {{x0, y1}, {x0, y0}}};
}

Place place(std::string id, double x, double y) {
  Place p;
  p.id = std::move(id);
  p.name = "Room " + p.id;
  p.pose = {x, y, 0.0};
  return p;
}

// A 20 m x 10 m hall with four places and a closed room ("vault") nobody can reach.
Map floorMap() {
  auto walls = box(0, 0, 20, 10);
  auto vault = box(14, 6, 18, 9);
  walls.insert(walls.end(), vault.begin(), vault.end());
  return Map("hall", walls,
             {place("A", 2, 2), place("B", 18, 2), place("C", 10, 5), place("D", 2, 8), place("vault", 16, 7.5)});
}

Task goTo(TaskId id, std::string destination) {
  Task t;
  t.id = id;
  t.type = TaskType::GoToLocation;
  t.destination = std::move(destination);
  t.owner_name = "Ann";
  t.window_end = kHourMs;
  return t;
}

Task deliver(TaskId id, std::string from, std::string to, std::string object) {
  Task t = goTo(id, std::move(to));
  t.type = TaskType::DeliverObject;
  t.start_location = std::move(from);
  t.object = std::move(object);
  return t;
}

class ExecutiveTest : public ::testing::Test {
 protected:
  explicit ExecutiveTest(ExecutiveOptions options = {})
      : map_(floorMap()), oracle_(map_), exec_("r1", oracle_, options) {}

  void publish(std::vector<Task> tasks) { exec_.setSchedule({"r1", ++revision_, now_, std::move(tasks)}, now_); }

  // One 100 ms step: the body drives straight at 2 m/s towards a Navigate goal and reports
  // arrival, or failure when the oracle knows no path.
  void step() {
    const Directive d = exec_.tick(now_, pose_, feedback_);
    directives_.push_back(d.kind);
    if (d.kind == Directive::Kind::Navigate) {
      if (d.goal_id != feedback_.goal_id) {
        feedback_ = {d.goal_id, NavFeedback::State::Working, ""};
        if (!oracle_.path(pose_.position(), d.goal.position()))
          feedback_ = {d.goal_id, NavFeedback::State::Failed, "no path"};
      }
      if (feedback_.state == NavFeedback::State::Working) {
        const Vec2 to_goal = d.goal.position() - pose_.position();
        if (to_goal.norm() <= 0.2) {
          pose_ = d.goal;
          feedback_.state = NavFeedback::State::Arrived;
          visited_.push_back(d.place);
        } else {
          const Vec2 p = pose_.position() + to_goal.normalized() * 0.2;
          pose_ = {p.x(), p.y(), 0.0};
        }
      }
    }
    for (auto& e : exec_.takeEvents()) events_.push_back(e);
    for (auto& s : exec_.takeUtterances()) said_.push_back(s);
    now_ += 100;
  }

  // Steps until `done` or `limit` of simulated time; true if `done` happened.
  bool runUntil(const std::function<bool()>& done, TimeMs limit = 10 * kMinuteMs) {
    for (const TimeMs end = now_ + limit; now_ < end;) {
      step();
      if (done()) return true;
    }
    return false;
  }

  bool ended(TaskId id) const {
    return std::any_of(events_.begin(), events_.end(), [&](const TaskEvent& e) {
      return e.task_id == id && (e.kind == TaskEventKind::Completed || e.kind == TaskEventKind::Failed);
    });
  }
  bool hasEvent(TaskId id, TaskEventKind kind) const {
    return std::any_of(events_.begin(), events_.end(),
                       [&](const TaskEvent& e) { return e.task_id == id && e.kind == kind; });
  }
  // The task's events other than ActionProgress, in order.
  std::vector<TaskEventKind> kinds(TaskId id) const {
    std::vector<TaskEventKind> out;
    for (const auto& e : events_)
      if (e.task_id == id && e.kind != TaskEventKind::ActionProgress) out.push_back(e.kind);
    return out;
  }
  // Task ids in the order of their events of `kind`.
  std::vector<TaskId> order(TaskEventKind kind) const {
    std::vector<TaskId> out;
    for (const auto& e : events_)
      if (e.kind == kind) out.push_back(e.task_id);
    return out;
  }
  const TaskEvent* last(TaskId id, TaskEventKind kind) const {
    const TaskEvent* found = nullptr;
    for (const auto& e : events_)
      if (e.task_id == id && e.kind == kind) found = &e;
    return found;
  }

  Map map_;
  TravelOracle oracle_;
  Executive exec_;
  std::int64_t revision_ = 0;
  TimeMs now_ = 0;
  Pose2 pose_{10, 2, 0};
  NavFeedback feedback_;
  std::vector<TaskEvent> events_;
  std::vector<std::string> said_;
  std::vector<std::string> visited_;
  std::vector<Directive::Kind> directives_;
};

using Kinds = std::vector<TaskEventKind>;
using TE = TaskEventKind;

TEST(Actions, EachTaskTypeBreaksIntoThePapersActions) {
  auto kindsOf = [](const Task& t) {
    std::vector<std::pair<ActionKind, std::string>> out;
    for (const auto& a : actionsFor(t)) out.emplace_back(a.kind, a.place);
    return out;
  };
  using V = std::vector<std::pair<ActionKind, std::string>>;
  EXPECT_EQ(kindsOf(goTo(1, "B")), (V{{ActionKind::Navigate, "B"}, {ActionKind::Ask, "B"}}));
  const auto d = actionsFor(deliver(2, "A", "B", "stapler"));
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(
      kindsOf(deliver(2, "A", "B", "stapler")),
      (V{{ActionKind::Navigate, "A"}, {ActionKind::Ask, "A"}, {ActionKind::Navigate, "B"}, {ActionKind::Ask, "B"}}));
  EXPECT_EQ(d[1].ask, AskKind::Load);
  EXPECT_EQ(d[3].ask, AskKind::Unload);
  EXPECT_EQ(d[3].object, "stapler");

  Task m = goTo(3, "C");
  m.type = TaskType::DeliverMessage;
  m.message = "the robot is charged";
  const auto ma = actionsFor(m);
  EXPECT_EQ(
      kindsOf(m),
      (V{{ActionKind::Navigate, "C"}, {ActionKind::Display, "C"}, {ActionKind::Speak, "C"}, {ActionKind::Ask, "C"}}));
  EXPECT_EQ(ma[1].text, "the robot is charged");
  EXPECT_NE(ma[2].text.find("the robot is charged"), std::string::npos);
  EXPECT_EQ(ma[3].ask, AskKind::Acknowledge);

  Task tp = goTo(4, "D");
  tp.type = TaskType::Telepresence;
  EXPECT_EQ(kindsOf(tp), (V{{ActionKind::Navigate, "D"}, {ActionKind::Telepresence, "D"}}));

  Task multi = goTo(5, "");
  multi.type = TaskType::MultiObjectDeliver;
  multi.stops = {{"A", StopAction::Pickup, "x"},
                 {"A", StopAction::Pickup, "y"},
                 {"C", StopAction::Dropoff, "y"},
                 {"B", StopAction::Dropoff, "x"}};
  EXPECT_EQ(kindsOf(multi), (V{{ActionKind::Navigate, "A"},
                               {ActionKind::Ask, "A"},
                               {ActionKind::Ask, "A"},
                               {ActionKind::Navigate, "C"},
                               {ActionKind::Ask, "C"},
                               {ActionKind::Navigate, "B"},
                               {ActionKind::Ask, "B"}}));
}

TEST_F(ExecutiveTest, GoToLocationNavigatesAsksAndCompletesAfterTheAskTimesOut) {
  publish({goTo(1, "B")});
  ASSERT_TRUE(runUntil([&] { return ended(1); }));
  EXPECT_EQ(kinds(1), (Kinds{TE::Started, TE::Completed}));
  EXPECT_EQ(visited_, (std::vector<std::string>{"B"}));
  ASSERT_EQ(said_.size(), 1u);  // the confirmation question
  const TaskEvent* timeout = nullptr;
  for (const auto& e : events_)
    if (e.detail.find("no answer") != std::string::npos) timeout = &e;
  ASSERT_NE(timeout, nullptr);
  EXPECT_NE(timeout->action.find("ask confirm"), std::string::npos);
  // Idle again, and nothing restarts the finished task while the schedule still lists it.
  const auto before = events_.size();
  runUntil([] { return false; }, 30 * kSecondMs);
  EXPECT_EQ(events_.size(), before);
  EXPECT_FALSE(exec_.status().task);
}

TEST_F(ExecutiveTest, AnAnswerEndsTheAskAtOnce) {
  publish({goTo(1, "C")});
  ASSERT_TRUE(runUntil([&] { return exec_.status().asking; }));
  const TimeMs asked = now_;
  EXPECT_TRUE(exec_.respond(now_));
  ASSERT_TRUE(runUntil([&] { return ended(1); }));
  EXPECT_LE(now_ - asked, 500);
  EXPECT_EQ(last(1, TE::Completed)->kind, TE::Completed);
  EXPECT_FALSE(exec_.respond(now_));  // nothing waits any more
}

TEST_F(ExecutiveTest, DeliverObjectLoadsAtTheStartAndUnloadsAtTheDestination) {
  publish({deliver(1, "A", "B", "stapler")});
  ASSERT_TRUE(runUntil([&] { return !exec_.status().carried.empty(); }));
  EXPECT_EQ(visited_, (std::vector<std::string>{"A"}));
  EXPECT_EQ(exec_.status().carried, (std::vector<std::string>{"stapler"}));
  ASSERT_TRUE(runUntil([&] { return ended(1); }));
  EXPECT_EQ(visited_, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(kinds(1), (Kinds{TE::Started, TE::Completed}));
  EXPECT_TRUE(exec_.status().carried.empty());
  ASSERT_EQ(said_.size(), 2u);
  EXPECT_NE(said_[0].find("stapler"), std::string::npos);
}

TEST_F(ExecutiveTest, DeliverMessageDisplaysSpeaksAndAsksForAcknowledgement) {
  Task m = goTo(1, "D");
  m.type = TaskType::DeliverMessage;
  m.message = "lunch is ready";
  publish({m});
  ASSERT_TRUE(runUntil([&] { return exec_.display() == "lunch is ready"; }));
  EXPECT_EQ(visited_, (std::vector<std::string>{"D"}));
  ASSERT_TRUE(runUntil([&] { return ended(1); }));
  EXPECT_EQ(kinds(1), (Kinds{TE::Started, TE::Completed}));
  ASSERT_EQ(said_.size(), 2u);  // the message, then the acknowledgement question
  EXPECT_NE(said_[0].find("lunch is ready"), std::string::npos);
  EXPECT_NE(said_[0].find("Ann"), std::string::npos);
  EXPECT_TRUE(exec_.display().empty());
}

TEST_F(ExecutiveTest, TelepresenceHoldsUntilTheWindowEndsOrTheSessionIsEnded) {
  Task tp = goTo(1, "C");
  tp.type = TaskType::Telepresence;
  tp.window_end = 3 * kMinuteMs;
  publish({tp});
  ASSERT_TRUE(runUntil([&] { return ended(1); }));
  EXPECT_GE(last(1, TE::Completed)->stamp, tp.window_end);
  EXPECT_LE(last(1, TE::Completed)->stamp, tp.window_end + 200);

  Task early = tp;
  early.id = 2;
  early.destination = "A";
  early.window_end = now_ + kHourMs;
  publish({early});
  ASSERT_TRUE(runUntil([&] { return exec_.status().asking; }));
  runUntil([] { return false; }, kMinuteMs);
  EXPECT_FALSE(ended(2));
  EXPECT_TRUE(exec_.respond(now_));
  ASSERT_TRUE(runUntil([&] { return ended(2); }, kSecondMs));
}

TEST_F(ExecutiveTest, MultiObjectDeliverVisitsItsStopsInTheScheduledOrder) {
  Task multi = goTo(1, "");
  multi.type = TaskType::MultiObjectDeliver;
  multi.stops = {{"D", StopAction::Pickup, "x"},
                 {"B", StopAction::Pickup, "y"},
                 {"A", StopAction::Dropoff, "x"},
                 {"C", StopAction::Dropoff, "y"}};
  publish({multi});
  ASSERT_TRUE(runUntil([&] { return exec_.status().carried.size() == 2; }));
  EXPECT_EQ(exec_.status().carried, (std::vector<std::string>{"x", "y"}));
  ASSERT_TRUE(runUntil([&] { return ended(1); }));
  EXPECT_EQ(visited_, (std::vector<std::string>{"D", "B", "A", "C"}));
  EXPECT_EQ(kinds(1), (Kinds{TE::Started, TE::Completed}));
}

TEST_F(ExecutiveTest, ANewHeadPreemptsAGoToWhichResumesAfterAndCompletes) {
  publish({goTo(1, "B")});
  ASSERT_TRUE(runUntil([&] { return now_ >= 2 * kSecondMs; }));
  ASSERT_EQ(exec_.status().action, "navigate");
  publish({goTo(2, "D"), goTo(1, "B")});
  ASSERT_TRUE(runUntil([&] { return ended(2); }));
  EXPECT_EQ(kinds(1), (Kinds{TE::Started, TE::Preempted}));
  EXPECT_EQ(last(1, TE::Preempted)->detail, "for task 2");
  EXPECT_EQ(kinds(2), (Kinds{TE::Started, TE::Completed}));
  ASSERT_TRUE(runUntil([&] { return ended(1); }));
  EXPECT_EQ(kinds(1), (Kinds{TE::Started, TE::Preempted, TE::Started, TE::Completed}));
  EXPECT_EQ(visited_, (std::vector<std::string>{"D", "B"}));  // B reached only after D
  EXPECT_EQ(order(TE::Completed), (std::vector<TaskId>{2, 1}));
}

TEST_F(ExecutiveTest, APreemptedAskIsAskedAgainAfterReturningToItsPlace) {
  publish({goTo(1, "B")});
  ASSERT_TRUE(runUntil([&] { return exec_.status().asking; }));
  publish({goTo(2, "D"), goTo(1, "B")});
  ASSERT_TRUE(runUntil([&] { return ended(1); }));
  EXPECT_EQ(visited_, (std::vector<std::string>{"B", "D", "B"}));
  EXPECT_EQ(kinds(1), (Kinds{TE::Started, TE::Preempted, TE::Started, TE::Completed}));
}

TEST_F(ExecutiveTest, ACarryingDeliveryIsNeverPreemptedAndTheNewHeadFollowsIt) {
  publish({deliver(1, "A", "B", "stapler")});
  ASSERT_TRUE(runUntil([&] { return !exec_.status().carried.empty(); }));
  publish({goTo(2, "D"), deliver(1, "A", "B", "stapler")});
  ASSERT_TRUE(runUntil([&] { return ended(2); }));
  EXPECT_EQ(kinds(1), (Kinds{TE::Started, TE::Completed}));
  EXPECT_EQ(order(TE::Completed), (std::vector<TaskId>{1, 2}));
  EXPECT_EQ(visited_, (std::vector<std::string>{"A", "B", "D"}));
}

TEST_F(ExecutiveTest, ADeliveryNotYetLoadedMayBePreempted) {
  publish({deliver(1, "A", "B", "stapler")});
  ASSERT_TRUE(runUntil([&] { return now_ >= kSecondMs; }));
  publish({goTo(2, "D"), deliver(1, "A", "B", "stapler")});
  ASSERT_TRUE(runUntil([&] { return ended(1); }));
  EXPECT_EQ(kinds(1), (Kinds{TE::Started, TE::Preempted, TE::Started, TE::Completed}));
  EXPECT_EQ(visited_, (std::vector<std::string>{"D", "A", "B"}));
}

TEST_F(ExecutiveTest, AMultiDeliveryIsPreemptedOnlyOnceNothingIsOnBoardAndDoesNotLoadAgain) {
  Task multi = goTo(1, "");
  multi.type = TaskType::MultiObjectDeliver;
  multi.stops = {{"A", StopAction::Pickup, "x"},
                 {"B", StopAction::Dropoff, "x"},
                 {"D", StopAction::Pickup, "y"},
                 {"C", StopAction::Dropoff, "y"}};
  publish({multi});
  ASSERT_TRUE(runUntil([&] { return !exec_.status().carried.empty(); }));
  publish({goTo(2, "C"), multi});  // while x is on board: waits until x is dropped off at B
  ASSERT_TRUE(runUntil([&] { return ended(1); }));
  EXPECT_EQ(kinds(1), (Kinds{TE::Started, TE::Preempted, TE::Started, TE::Completed}));
  EXPECT_EQ(visited_, (std::vector<std::string>{"A", "B", "C", "D", "C"}));
  int loads = 0;
  for (const auto& s : said_) loads += s.find("Please put the") != std::string::npos;
  EXPECT_EQ(loads, 2);  // x once, y once
}

TEST_F(ExecutiveTest, ACurrentTaskMissingFromANewRevisionIsAbortedAtOnce) {
  publish({goTo(1, "B"), goTo(2, "D")});
  ASSERT_TRUE(runUntil([&] { return now_ >= 2 * kSecondMs; }));
  publish({goTo(2, "D")});  // the server cancelled task 1
  step();
  EXPECT_EQ(exec_.status().task->id, 2);
  ASSERT_TRUE(runUntil([&] { return ended(2); }));
  EXPECT_EQ(kinds(1), (Kinds{TE::Started}));  // no event: the server already ended it
  EXPECT_EQ(visited_, (std::vector<std::string>{"D"}));
}

TEST_F(ExecutiveTest, OlderRevisionsAreIgnored) {
  exec_.setSchedule({"r1", 5, 0, {goTo(1, "B")}}, now_);
  exec_.setSchedule({"r1", 4, 0, {goTo(2, "D")}}, now_);
  exec_.setSchedule({"other", 9, 0, {goTo(3, "D")}}, now_);
  step();
  EXPECT_EQ(exec_.status().task->id, 1);
  EXPECT_EQ(exec_.status().schedule_revision, 5);
}

// A forged schedule with a revision far ahead (INT64_MAX) would make every honest revision
// "older" and lock the robot to it: refused, and the server's next revision is still taken.
TEST_F(ExecutiveTest, ARevisionFarAheadOfTheFleetClockIsRefused) {
  EXPECT_TRUE(exec_.setSchedule({"r1", now_, 0, {goTo(1, "B")}}, now_));
  EXPECT_FALSE(exec_.setSchedule({"r1", std::numeric_limits<std::int64_t>::max(), 0, {goTo(2, "D")}}, now_));
  EXPECT_FALSE(exec_.setSchedule({"r1", now_ + Executive::kMaxRevisionLead + 1, 0, {goTo(2, "D")}}, now_));
  const std::int64_t honest = now_ + 1;
  EXPECT_TRUE(exec_.setSchedule({"r1", honest, 0, {goTo(3, "C")}}, now_));
  step();
  EXPECT_EQ(exec_.status().task->id, 3);
  EXPECT_EQ(exec_.status().schedule_revision, honest);
}

TEST_F(ExecutiveTest, AnUnreachableGoalFailsTheTaskWithTheReason) {
  publish({goTo(1, "vault"), goTo(2, "A")});
  ASSERT_TRUE(runUntil([&] { return ended(1); }));
  EXPECT_EQ(kinds(1), (Kinds{TE::Started, TE::Failed}));
  EXPECT_NE(last(1, TE::Failed)->detail.find("navigate to vault: no path"), std::string::npos);
  ASSERT_TRUE(runUntil([&] { return ended(2); }));
  EXPECT_EQ(kinds(2), (Kinds{TE::Started, TE::Completed}));
}

TEST_F(ExecutiveTest, AnUnknownPlaceFailsTheTask) {
  publish({goTo(1, "nowhere")});
  ASSERT_TRUE(runUntil([&] { return ended(1); }, kSecondMs));
  EXPECT_NE(last(1, TE::Failed)->detail.find("unknown place 'nowhere'"), std::string::npos);
}

TEST_F(ExecutiveTest, ATaskStartsSoAsToArriveAtItsPlannedStart) {
  Task later = goTo(1, "B");  // 8 m away: 16 s at the oracle's 0.5 m/s
  later.planned_start = 60 * kSecondMs;
  publish({later});
  ASSERT_TRUE(runUntil([&] { return hasEvent(1, TE::Started); }));
  EXPECT_GE(now_, 60 * kSecondMs - 17 * kSecondMs);
  EXPECT_LE(now_, 60 * kSecondMs - 15 * kSecondMs);
  EXPECT_EQ(exec_.status().action, "navigate");
}

TEST_F(ExecutiveTest, TheDialogHoldsTheRobotKeepsItsTaskAndPausesTheAsk) {
  publish({goTo(1, "C")});
  ASSERT_TRUE(runUntil([&] { return exec_.status().asking; }));
  exec_.setInDialog(true, now_);
  directives_.clear();
  runUntil([] { return false; }, kMinuteMs);  // longer than the ask timeout
  EXPECT_FALSE(ended(1));
  EXPECT_TRUE(std::all_of(directives_.begin(), directives_.end(), [](auto k) { return k == Directive::Kind::Hold; }));
  EXPECT_EQ(exec_.status().task->id, 1);
  exec_.setInDialog(false, now_);
  const TimeMs back = now_;
  ASSERT_TRUE(runUntil([&] { return ended(1); }));
  EXPECT_GE(now_ - back, 15 * kSecondMs);  // the ask had most of its 20 s left
}

TEST_F(ExecutiveTest, CompletingTheCarriedDeliveryOnTheSpotEndsTheTask) {
  publish({deliver(1, "A", "B", "stapler")});
  EXPECT_FALSE(exec_.completeCarriedDelivery(now_));
  ASSERT_TRUE(runUntil([&] { return !exec_.status().carried.empty(); }));
  step();
  EXPECT_TRUE(exec_.completeCarriedDelivery(now_));
  for (auto& e : exec_.takeEvents()) events_.push_back(e);
  EXPECT_EQ(kinds(1), (Kinds{TE::Started, TE::Completed}));
  EXPECT_NE(last(1, TE::Completed)->detail.find("on the spot"), std::string::npos);
  EXPECT_TRUE(exec_.status().carried.empty());
  EXPECT_EQ(visited_, (std::vector<std::string>{"A"}));
}

TEST_F(ExecutiveTest, StatusReportsTheActionDestinationAndAnEta) {
  publish({deliver(1, "A", "B", "stapler")});
  step();
  const ExecutionStatus s = exec_.status();
  ASSERT_TRUE(s.task);
  EXPECT_EQ(s.action, "navigate");
  EXPECT_EQ(s.destination, "A");
  // 8 m to A, 16 m to B at 0.5 m/s, two asks of 20 s.
  EXPECT_NEAR(static_cast<double>(exec_.eta(now_, pose_) - now_), 48000 + 40000, 1500);
  EXPECT_EQ(s.schedule_revision, 1);
  publish({goTo(2, "vault")});
  step();
  EXPECT_EQ(exec_.eta(now_, pose_), 0);  // no way there: unknown
}

class FailingAsks : public ExecutiveTest {
 protected:
  FailingAsks() : ExecutiveTest({.on_ask_timeout = AskTimeout::Fail}) {}
};

TEST_F(FailingAsks, AnUnansweredAskFailsTheTaskWhenSoConfigured) {
  publish({deliver(1, "A", "B", "stapler")});
  ASSERT_TRUE(runUntil([&] { return ended(1); }));
  EXPECT_EQ(kinds(1), (Kinds{TE::Started, TE::Failed}));
  EXPECT_NE(last(1, TE::Failed)->detail.find("ask load 'stapler' at A: no answer within 20 s"), std::string::npos);
  EXPECT_EQ(visited_, (std::vector<std::string>{"A"}));
}

TEST(ExecutiveOptionsTest, RejectsANonPositiveAskTimeout) {
  EXPECT_THROW((ExecutiveOptions{.ask_timeout = 0}.validate()), std::invalid_argument);
}

}  // namespace
}  // namespace cobot::executive
