// The paper's four demonstrations (Table 1, Figures 2-4) end to end: a passer-by talks to a
// cobot-robot over the dialog topics while it works, and the real cobot-server books, cancels,
// schedules and mails; the simulated robot drives it all out on the sim clock. Each test
// asserts what the person hears (the paper's lines), what the server records, and the order
// in which the robot finishes its tasks. (tests/dialog/demonstrations_test.cc has the same
// conversations against the dialog core alone.)
#include "tests/e2e/fleet_harness.h"

#include "common/map.h"

namespace cobot::e2e {
namespace {

using Lines = std::vector<std::string>;

const std::string kRobot = "cobot1";
constexpr const char* kAnythingElse = "Anything else I can do for you?";

// The robot is under way on `task`: it reports it and is driving.
bool underWay(Fleet& fleet, TaskId task, TimeMs sim_deadline) {
  return fleet.until(
      [&] {
        const auto s = fleet.latestStatus(kRobot);
        return s && s->current_task == task && s->mode == RobotMode::Executing && s->current_action == "navigate";
      },
      sim_deadline);
}

// The robot drives `metres` from where it is now (the simulator's ground truth).
bool drives(Fleet& fleet, double metres, TimeMs sim_deadline) {
  std::optional<sim::GroundTruth> from;
  return fleet.until(
      [&] {
        const auto at = fleet.truth(kRobot);
        if (!from) from = at;
        return at && (at->pose.position() - from->pose.position()).norm() >= metres;
      },
      sim_deadline);
}

// The dialog is over and the robot back on `task` (its own schedule, not the dialog).
bool backOn(Fleet& fleet, TaskId task, TimeMs sim_deadline) {
  return fleet.until(
      [&] {
        const auto s = fleet.latestStatus(kRobot);
        return s && s->current_task == task && s->mode != RobotMode::InDialog;
      },
      sim_deadline);
}

std::vector<Task> tasksOtherThan(Fleet& fleet, TaskId id) {
  std::vector<Task> out;
  for (auto& t : fleet.tasks())
    if (t.id != id) out.push_back(t);
  return out;
}

// When the server recorded the task's completion (its last stored event).
TimeMs completedAt(Fleet& fleet, TaskId id) {
  const auto log = fleet.storedEvents(id);
  return !log.empty() && log.back().kind == "completed" ? log.back().time : -1;
}

// Table 1: "Go to the meeting room." -> the robot confirms its grounding -> "Yes." -> (the
// booker's name) -> a GoToLocation to 7405 is booked for now, and the robot drives there.
TEST(Demonstration, Table1GoToTheMeetingRoom) {
  Fleet fleet({.robots = {{kRobot, "lobby"}}, .rate = 10});
  ASSERT_TRUE(fleet.ready()) << fleet.logs();

  EXPECT_EQ(fleet.pressSpeak(kRobot).say, (Lines{"Hello, what can I do for you?"})) << fleet.logs();
  EXPECT_EQ(fleet.talk(kRobot, "Go to the meeting room.").say,
            (Lines{"I am going to \u201Cthe meeting room\u201D, Room 7405, is that correct?"}));
  EXPECT_TRUE(fleet.tasks().empty()) << "nothing is booked before the user confirms";
  // Beyond the paper's Table 1, whose dialog could not ask for a name yet: the booker owns the
  // task, so that they can cancel it.
  EXPECT_EQ(fleet.talk(kRobot, "Yes.").say, (Lines{"May I have your name?"})) << fleet.logs();
  EXPECT_EQ(fleet.talk(kRobot, "Ana Lima").say,
            (Lines{"Going to \u201Cthe meeting room\u201D, Room 7405.", kAnythingElse}))
      << fleet.logs();
  const auto bye = fleet.talk(kRobot, "No, thank you.");
  EXPECT_TRUE(bye.ended) << ::testing::PrintToString(bye.say);

  const auto tasks = fleet.tasks();
  ASSERT_EQ(tasks.size(), 1u) << fleet.logs();
  const Task& go = tasks[0];
  EXPECT_EQ(go.type, TaskType::GoToLocation);
  EXPECT_EQ(go.destination, "7405");
  EXPECT_EQ(go.robot, kRobot);
  EXPECT_EQ(go.owner_name, "Ana Lima");
  EXPECT_EQ(fleet.finished(go.id, 6 * kMinuteMs), TaskStatus::Completed) << fleet.logs();

  // It is at the meeting room.
  auto loaded = loadMap(defaultMapPath());
  ASSERT_TRUE(std::holds_alternative<Map>(loaded));
  const Map& map = std::get<Map>(loaded);
  const auto truth = fleet.truth(kRobot);
  ASSERT_TRUE(truth);
  const Place* room = map.findPlace("7405");
  ASSERT_TRUE(room);
  EXPECT_LT((truth->pose.position() - room->pose.position()).norm(), 1.0) << truth->pose.x << ", " << truth->pose.y;
  const auto log = kinds(fleet.storedEvents(go.id));
  EXPECT_EQ(log.front(), "booked");
  EXPECT_NE(std::find(log.begin(), log.end(), "started"), log.end()) << ::testing::PrintToString(log);
}

// Figure 2: during a GoToLocation someone who is neither its owner nor an administrator asks
// the robot to cancel it and is refused; the robot goes on. Then the owner asks, gives their
// name, and the task is cancelled, with a notice mailed to the owner.
TEST(Demonstration, Figure2OnlyTheOwnerCancelsByDialog) {
  // Both are users, not administrators; the server's dialog policy is the paper's name check.
  Fleet fleet({.robots = {{kRobot, "lobby"}},
               .rate = 10,
               .users = {{"Joydeep Biswas", "joydeep@example.org", false, "joydeep-password"},
                         {"Brian Coltin", "brian@example.org", false, "brian-password"}}});
  ASSERT_TRUE(fleet.ready()) << fleet.logs();

  // Joydeep Biswas booked it on the web (the test administrator books it for him).
  const auto trip = fleet.book(windowTask(TaskType::GoToLocation, "7431", "Joydeep Biswas", "joydeep@example.org"),
                               BookingMode::AfterCurrent, kRobot);
  ASSERT_TRUE(trip && trip->status == ReplyStatus::Success) << (trip ? trip->reason : "no reply");
  ASSERT_TRUE(underWay(fleet, trip->task_id, 2 * kMinuteMs)) << fleet.logs();
  ASSERT_TRUE(drives(fleet, 2.0, fleet.simNow() + kMinuteMs)) << fleet.logs();

  // Brian Coltin, another user, may not cancel it.
  fleet.pressSpeak(kRobot);
  EXPECT_EQ(fleet.talk(kRobot, "Cancel your task").say, (Lines{"May I have your name?"})) << fleet.logs();
  EXPECT_EQ(fleet.talk(kRobot, "Brian Coltin").say, (Lines{"Sorry, I cannot cancel the task for you.", kAnythingElse}));
  EXPECT_TRUE(fleet.talk(kRobot, "No, thank you.").ended);
  auto t = fleet.task(trip->task_id);
  ASSERT_TRUE(t);
  EXPECT_FALSE(isTerminal(t->status)) << toString(t->status);
  ASSERT_TRUE(backOn(fleet, trip->task_id, fleet.simNow() + kMinuteMs)) << "the task goes on\n" << fleet.logs();
  ASSERT_TRUE(underWay(fleet, trip->task_id, fleet.simNow() + kMinuteMs)) << fleet.logs();
  ASSERT_TRUE(drives(fleet, 2.0, fleet.simNow() + kMinuteMs)) << "it drives on\n" << fleet.logs();

  // Its owner may.
  fleet.pressSpeak(kRobot);
  EXPECT_EQ(fleet.talk(kRobot, "Cancel your task").say, (Lines{"May I have your name?"}));
  EXPECT_EQ(fleet.talk(kRobot, "Joydeep Biswas").say,
            (Lines{"Task has been cancelled. Anything else I can do for you?"}))
      << fleet.logs();
  EXPECT_TRUE(fleet.talk(kRobot, "No, thank you.").ended);

  t = fleet.task(trip->task_id);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->status, TaskStatus::Cancelled);
  const auto log = fleet.storedEvents(trip->task_id);
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back().kind, "cancelled") << ::testing::PrintToString(kinds(log));
  EXPECT_NE(log.back().detail.find("Joydeep Biswas"), std::string::npos) << log.back().detail;
  // The robot drops it, and the owner is told by mail (the notice spool, without SMTP).
  EXPECT_TRUE(fleet.until(
      [&] {
        const auto s = fleet.latestStatus(kRobot);
        return s && s->current_task == 0 && s->mode == RobotMode::Idle;
      },
      fleet.simNow() + kMinuteMs))
      << fleet.logs();
  std::vector<std::string> mail;
  EXPECT_TRUE(fleet.until([&] { return !(mail = fleet.notices()).empty(); }, fleet.simNow() + kMinuteMs))
      << "no notice spooled\n"
      << fleet.logs();
  ASSERT_EQ(mail.size(), 1u);
  EXPECT_NE(mail[0].find("joydeep@example.org"), std::string::npos) << mail[0];
  EXPECT_NE(mail[0].find("Subject: CoBot task #" + std::to_string(trip->task_id) + " was cancelled"), std::string::npos)
      << mail[0];
}

// Figure 3: during a GoToLocation, Adam books a GoToLocation for now; the robot does his
// first, then resumes the interrupted one and completes it.
TEST(Demonstration, Figure3AdamBooksAGoToLocationNow) {
  Fleet fleet({.robots = {{kRobot, "lobby"}}, .rate = 10});
  ASSERT_TRUE(fleet.ready()) << fleet.logs();

  const auto first = fleet.book(windowTask(TaskType::GoToLocation, "7415", "Manuela Veloso", "manuela@example.org"),
                                BookingMode::AfterCurrent, kRobot);
  ASSERT_TRUE(first && first->status == ReplyStatus::Success) << (first ? first->reason : "no reply");
  ASSERT_TRUE(underWay(fleet, first->task_id, 2 * kMinuteMs)) << fleet.logs();
  ASSERT_TRUE(drives(fleet, 2.0, fleet.simNow() + kMinuteMs)) << fleet.logs();

  fleet.pressSpeak(kRobot);
  EXPECT_EQ(fleet.talk(kRobot, "My name is Adam").say, (Lines{"Nice to meet you, Adam. What can I do for you?"}));
  EXPECT_EQ(fleet.talk(kRobot, "Go to room 7420").say, (Lines{"Going to Room 7420.", kAnythingElse})) << fleet.logs();
  EXPECT_TRUE(fleet.talk(kRobot, "No, thank you.").ended);

  const auto others = tasksOtherThan(fleet, first->task_id);
  ASSERT_EQ(others.size(), 1u) << fleet.logs();
  const Task adams = others[0];
  EXPECT_EQ(adams.type, TaskType::GoToLocation);
  EXPECT_EQ(adams.destination, "7420");
  EXPECT_EQ(adams.owner_name, "Adam");
  EXPECT_EQ(adams.robot, kRobot);

  EXPECT_EQ(fleet.finished(adams.id, 10 * kMinuteMs), TaskStatus::Completed) << fleet.logs();
  EXPECT_EQ(fleet.finished(first->task_id, 15 * kMinuteMs), TaskStatus::Completed) << fleet.logs();

  const auto interrupted = kinds(fleet.storedEvents(first->task_id));
  const auto preempted = std::find(interrupted.begin(), interrupted.end(), "preempted");
  ASSERT_NE(preempted, interrupted.end()) << ::testing::PrintToString(interrupted);
  EXPECT_NE(std::find(preempted, interrupted.end(), "started"), interrupted.end()) << "resumed after Adam's task";
  EXPECT_LT(completedAt(fleet, adams.id), completedAt(fleet, first->task_id)) << "Adam's task is done first";
  // The robot reported it the same way: Adam's Completed event before the interrupted one's.
  std::vector<TaskId> completions;
  for (const auto& e : fleet.events())
    if (e.kind == TaskEventKind::Completed) completions.push_back(e.task_id);
  EXPECT_EQ(completions, (std::vector<TaskId>{adams.id, first->task_id}));
}

// Figure 4: during a DeliverObject with the object on board, an inquiry is answered with the
// task and its destination; a task for now is refused (the robot is carrying); the same task
// once the robot is done is booked, and done after the delivery.
TEST(Demonstration, Figure4InquiryThenNowRefusedThenAfterCurrentBooked) {
  // Asks wait long enough for the answer to the load ask to be what loads the cups.
  Fleet fleet({.robots = {{kRobot, "lobby"}}, .rate = 10, .ask_timeout_s = 15});
  ASSERT_TRUE(fleet.ready()) << fleet.logs();

  Task cups = windowTask(TaskType::DeliverObject, "7446", "Lena Fischer", "lena@example.org");
  cups.start_location = "7447";
  cups.object = "cups";
  const auto delivery = fleet.book(cups, BookingMode::AfterCurrent, kRobot);
  ASSERT_TRUE(delivery && delivery->status == ReplyStatus::Success) << (delivery ? delivery->reason : "no reply");
  // At the kitchen it asks for the cups; someone puts them in and says so.
  ASSERT_TRUE(fleet.hasSaid(kRobot, "Please put the cups in my basket", 5 * kMinuteMs)) << fleet.logs();
  fleet.tell(kRobot, "Done, thanks.");
  ASSERT_TRUE(fleet.hasSaid(kRobot, "Thank you.", fleet.simNow() + kMinuteMs)) << "the answer was heard\n"
                                                                               << fleet.logs();
  ASSERT_TRUE(fleet.until(
      [&] {
        const auto s = fleet.latestStatus(kRobot);
        return s && s->current_task == delivery->task_id && s->objects_carried == std::vector<std::string>{"cups"};
      },
      fleet.simNow() + kMinuteMs))
      << fleet.logs();
  ASSERT_TRUE(underWay(fleet, delivery->task_id, fleet.simNow() + kMinuteMs)) << fleet.logs();
  ASSERT_TRUE(drives(fleet, 2.0, fleet.simNow() + kMinuteMs)) << fleet.logs();

  fleet.pressSpeak(kRobot);
  EXPECT_EQ(fleet.talk(kRobot, "What are you doing?").say,
            (Lines{"I am on my way to deliver the cups to Room 7446.", kAnythingElse}))
      << fleet.logs();
  EXPECT_EQ(fleet.talk(kRobot, "Could you go to room 7450?").say, (Lines{"May I have your name?"})) << fleet.logs();
  EXPECT_EQ(fleet.talk(kRobot, "Adam").say, (Lines{"I am sorry I cannot schedule this task.", kAnythingElse}))
      << fleet.logs();
  EXPECT_TRUE(tasksOtherThan(fleet, delivery->task_id).empty()) << "nothing booked for now";
  EXPECT_EQ(fleet.talk(kRobot, "Go to room 7450 once you are done").say,
            (Lines{"Going to Room 7450 after I finish my current task.", kAnythingElse}))
      << fleet.logs();
  EXPECT_TRUE(fleet.talk(kRobot, "No, thank you.").ended);

  const auto others = tasksOtherThan(fleet, delivery->task_id);
  ASSERT_EQ(others.size(), 1u) << fleet.logs();
  const Task later = others[0];
  EXPECT_EQ(later.type, TaskType::GoToLocation);
  EXPECT_EQ(later.destination, "7450");
  EXPECT_EQ(later.robot, kRobot);
  EXPECT_EQ(later.owner_name, "Adam");

  // At Lena's office she takes the cups.
  ASSERT_TRUE(fleet.hasSaid(kRobot, "I have brought the cups", 10 * kMinuteMs)) << fleet.logs();
  fleet.tell(kRobot, "Thanks, I got them.");
  EXPECT_EQ(fleet.finished(delivery->task_id, 10 * kMinuteMs), TaskStatus::Completed) << fleet.logs();
  // Both of its asks were answered by the people there, not left to time out.
  Lines asks;
  for (const auto& e : fleet.events())
    if (e.task_id == delivery->task_id && e.kind == TaskEventKind::ActionProgress && e.action.starts_with("ask ") &&
        e.detail != "started")
      asks.push_back(e.action + ": " + e.detail);
  EXPECT_EQ(asks, (Lines{"ask load 'cups' at 7447: answered", "ask unload 'cups' at 7446: answered"}));
  EXPECT_EQ(fleet.finished(later.id, 15 * kMinuteMs), TaskStatus::Completed) << fleet.logs();
  const auto d = fleet.storedEvents(delivery->task_id);
  const auto kd = kinds(d);
  EXPECT_EQ(std::find(kd.begin(), kd.end(), "preempted"), kd.end()) << ::testing::PrintToString(kd);
  ASSERT_FALSE(d.empty());
  for (const auto& e : fleet.storedEvents(later.id)) {
    if (e.kind == "started") {
      EXPECT_GE(e.time, d.back().time) << "started only after the delivery ended";
    }
  }
  EXPECT_LT(completedAt(fleet, delivery->task_id), completedAt(fleet, later.id));
}

}  // namespace
}  // namespace cobot::e2e
