// The paper's demonstrations (Table 1, Figures 2-4) and the introduction's "thanks, I got it",
// at the level of the dialog core with the fake scheduling agent.
#include "robot/dialog/dialog_manager.h"

#include "dialog_world.h"

#include <gtest/gtest.h>

namespace cobot::dialog {
namespace {

using testing::goTo;
using testing::World;
using Lines = std::vector<std::string>;

constexpr TimeMs kT0 = 1'800'000'000'000;

Task carriedDelivery() {
  Task t;
  t.id = 12;
  t.type = TaskType::DeliverObject;
  t.start_location = "7420";
  t.destination = "7412";
  t.object = "mail";
  t.owner_name = "Manuela Veloso";
  t.planned_end = kT0 + 4 * kMinuteMs;
  return t;
}

TEST(Demonstration, Table1GoToTheMeetingRoomIsConfirmedThenBooked) {
  World w;
  w.dialog.start(kT0);
  DialogStep s = w.dialog.hear("Go to the meeting room.", kT0 + kSecondMs);
  EXPECT_EQ(s.say, (Lines{"I am going to \u201Cthe meeting room\u201D, Room 7405, is that correct?"}));
  EXPECT_TRUE(w.agent.bookings.empty());
  s = w.dialog.hear("Yes.", kT0 + 2 * kSecondMs);
  // Beyond the paper's Table 1 (its dialog could not yet ask a name): the booker owns the task.
  EXPECT_EQ(s.say, (Lines{"May I have your name?"}));
  s = w.dialog.hear("Ana Lima", kT0 + 3 * kSecondMs);
  ASSERT_FALSE(s.say.empty());
  EXPECT_EQ(s.say.front(), "Going to \u201Cthe meeting room\u201D, Room 7405.");
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  EXPECT_EQ(w.agent.bookings[0].task.owner_name, "Ana Lima");
  EXPECT_EQ(w.agent.bookings[0].task.type, TaskType::GoToLocation);
  EXPECT_EQ(w.agent.bookings[0].task.destination, "7405");
  EXPECT_EQ(w.agent.bookings[0].mode, BookingMode::Now);
}

TEST(Demonstration, Figure2TheOwnerCancelsTheCurrentTask) {
  World w;
  w.agent.robot.current = goTo("7405", "Manuela Veloso", kT0 + kMinuteMs);
  w.dialog.start(kT0);
  DialogStep s = w.dialog.hear("Cancel your task", kT0 + kSecondMs);
  EXPECT_EQ(s.say, (Lines{"May I have your name?"}));
  s = w.dialog.hear("Manuela Veloso", kT0 + 2 * kSecondMs);
  EXPECT_EQ(s.say, (Lines{"Task has been cancelled. Anything else I can do for you?"}));
  EXPECT_EQ(s.state, DialogState::AnythingElse);
  EXPECT_FALSE(w.agent.robot.current);
  EXPECT_EQ(w.agent.cancel_requests, (Lines{"Manuela Veloso"}));
}

TEST(Demonstration, Figure2SomeoneElseCannotCancel) {
  World w;
  w.agent.robot.current = goTo("7405", "Manuela Veloso", kT0 + kMinuteMs);
  w.dialog.start(kT0);
  w.dialog.hear("never mind, cancel that", kT0 + kSecondMs);
  const DialogStep s = w.dialog.hear("I'm Brian Coltin", kT0 + 2 * kSecondMs);
  EXPECT_EQ(s.say, (Lines{"Sorry, I cannot cancel the task for you.", "Anything else I can do for you?"}));
  ASSERT_TRUE(w.agent.robot.current);
  EXPECT_EQ(w.agent.cancel_requests, (Lines{"Brian Coltin"}));
}

TEST(Demonstration, Figure3AdamBooksAGoToLocationNow) {
  World w;
  w.agent.robot.current = goTo("7401", "Manuela Veloso", kT0 + 3 * kMinuteMs);
  w.dialog.start(kT0);
  DialogStep s = w.dialog.hear("My name is Adam", kT0 + kSecondMs);
  EXPECT_EQ(s.say, (Lines{"Nice to meet you, Adam. What can I do for you?"}));
  s = w.dialog.hear("Go to room 7402", kT0 + 2 * kSecondMs);
  EXPECT_EQ(s.say, (Lines{"Going to Room 7402.", "Anything else I can do for you?"}));
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  const auto& b = w.agent.bookings[0];
  EXPECT_EQ(b.mode, BookingMode::Now);
  EXPECT_EQ(b.task.window_start, kT0 + 2 * kSecondMs);
  EXPECT_EQ(b.task.owner_name, "Adam");
  EXPECT_EQ(b.task.destination, "7402");
  s = w.dialog.hear("No, thank you", kT0 + 3 * kSecondMs);
  EXPECT_TRUE(s.ended);
}

TEST(Demonstration, Figure4InquiryThenNowRefusedThenAfterCurrentBooked) {
  World w;
  w.agent.robot.current = carriedDelivery();
  w.agent.robot.carrying = true;
  w.dialog.start(kT0);
  DialogStep s = w.dialog.hear("What are you doing?", kT0 + kSecondMs);
  EXPECT_EQ(s.say, (Lines{"I am on my way to deliver the mail to Room 7412.", "Anything else I can do for you?"}));
  s = w.dialog.hear("Could you go to room 7401?", kT0 + 2 * kSecondMs);
  EXPECT_EQ(s.say, (Lines{"May I have your name?"}));
  s = w.dialog.hear("Adam", kT0 + 2 * kSecondMs + 500);
  EXPECT_EQ(s.say, (Lines{"I am sorry I cannot schedule this task.", "Anything else I can do for you?"}));
  EXPECT_TRUE(w.agent.bookings.empty());
  s = w.dialog.hear("OK, then do it after your current task", kT0 + 3 * kSecondMs);
  EXPECT_EQ(s.say, (Lines{"Going to Room 7401 after I finish my current task.", "Anything else I can do for you?"}));
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  EXPECT_EQ(w.agent.bookings[0].mode, BookingMode::AfterCurrent);
  EXPECT_EQ(w.agent.bookings[0].task.window_start, carriedDelivery().planned_end);
  EXPECT_EQ(w.agent.bookings[0].task.destination, "7401");
}

TEST(Demonstration, Figure4SaidInFullAfterTheRefusal) {
  World w;
  w.agent.robot.current = carriedDelivery();
  w.agent.robot.carrying = true;
  w.dialog.start(kT0);
  w.dialog.hear("go to room 7401", kT0 + kSecondMs);
  w.dialog.hear("Adam", kT0 + kSecondMs + 500);
  const DialogStep s = w.dialog.hear("go to room 7401 once you are done", kT0 + 2 * kSecondMs);
  EXPECT_EQ(s.say.front(), "Going to Room 7401 after I finish my current task.");
  EXPECT_EQ(w.agent.bookings.at(0).mode, BookingMode::AfterCurrent);
}

TEST(Demonstration, ThanksIGotItFromTheOwnerCompletesTheDelivery) {
  World w;
  w.agent.robot.current = carriedDelivery();
  w.agent.robot.carrying = true;
  w.dialog.start(kT0);
  DialogStep s = w.dialog.hear("Thanks, I got the package", kT0 + kSecondMs);
  EXPECT_EQ(s.say, (Lines{"May I have your name?"}));
  s = w.dialog.hear("Manuela Veloso", kT0 + 2 * kSecondMs);
  EXPECT_EQ(s.say.front(), "You are welcome. I have marked your delivery as done.");
  EXPECT_FALSE(w.agent.robot.current);
}

TEST(Demonstration, ThanksIGotItFromSomeoneElseDoesNotComplete) {
  World w;
  w.agent.robot.current = carriedDelivery();
  w.agent.robot.carrying = true;
  w.dialog.start(kT0);
  w.dialog.hear("I'm Brian", kT0 + kSecondMs);
  const DialogStep s = w.dialog.hear("thanks I got it", kT0 + 2 * kSecondMs);
  EXPECT_EQ(s.say.front(), "Sorry, this delivery is for someone else.");
  EXPECT_TRUE(w.agent.robot.current);
  EXPECT_EQ(w.agent.completions, (Lines{"Brian"}));
}

}  // namespace
}  // namespace cobot::dialog

namespace cobot::dialog {
namespace {

// Table 1 on the floor the project ships (deploy/maps/office_floor.yaml).
TEST(Demonstration, Table1OnTheDefaultFloor) {
  auto loaded = loadMap(defaultMapPath());
  if (!std::holds_alternative<Map>(loaded)) GTEST_SKIP() << std::get<MapError>(loaded).message();
  const Map& map = std::get<Map>(loaded);
  testing::FakeAgent agent;
  KnowledgeBase kb(map);
  RequestHandler handler(agent, map);
  DialogManager dialog(kb, handler, [&] { return agent.robot; });
  dialog.start(kT0);
  DialogStep s = dialog.hear("Go to the meeting room.", kT0 + kSecondMs);
  EXPECT_EQ(s.say, (Lines{"I am going to \u201Cthe meeting room\u201D, Room 7405, is that correct?"}));
  s = dialog.hear("Yes.", kT0 + 2 * kSecondMs);
  EXPECT_EQ(s.say, (Lines{"May I have your name?"}));
  s = dialog.hear("Ana Lima", kT0 + 3 * kSecondMs);
  ASSERT_FALSE(s.say.empty());
  EXPECT_EQ(s.say.front(), "Going to \u201Cthe meeting room\u201D, Room 7405.");
  ASSERT_EQ(agent.bookings.size(), 1u);
  EXPECT_EQ(agent.bookings[0].task.destination, "7405");
  EXPECT_FALSE(validateTask(agent.bookings[0].task, map, kT0 + 2 * kSecondMs));
}

}  // namespace
}  // namespace cobot::dialog
