#include "robot/dialog/dialog_manager.h"

#include "dialog_world.h"

#include <gtest/gtest.h>

namespace cobot::dialog {
namespace {

using testing::World;

constexpr TimeMs kT0 = 1'800'000'000'000;

bool says(const DialogStep& step, std::string_view text) {
  for (const auto& s : step.say)
    if (s.find(text) != std::string::npos) return true;
  return false;
}

TEST(DialogManager, StartGreetsAndListens) {
  World w;
  const DialogStep s = w.dialog.start(kT0);
  EXPECT_EQ(s.state, DialogState::Listening);
  EXPECT_FALSE(s.say.empty());
  EXPECT_TRUE(w.dialog.active());
}

TEST(DialogManager, EveryWaitingStateTimesOutAfterOneReprompt) {
  DialogOptions o;
  struct Setup {
    DialogState state;
    std::vector<std::string> inputs;
    TimeMs timeout;
  };
  const std::vector<Setup> setups{
      {DialogState::Listening, {}, o.listen_timeout},
      {DialogState::Confirming, {"go to the meeting room"}, o.confirm_timeout},
      {DialogState::Choosing, {"go to the meeting room", "no"}, o.choose_timeout},
      {DialogState::AskingSlot, {"go"}, o.ask_timeout},
      {DialogState::AnythingElse, {"what are you doing"}, o.anything_else_timeout},
  };
  for (const auto& setup : setups) {
    World w;
    w.dialog.start(kT0);
    TimeMs t = kT0;
    for (const auto& in : setup.inputs) w.dialog.hear(in, t += kSecondMs);
    ASSERT_EQ(w.dialog.state(), setup.state) << toString(setup.state);
    EXPECT_TRUE(w.dialog.tick(t + setup.timeout - 1).say.empty()) << toString(setup.state);
    const DialogStep again = w.dialog.tick(t + setup.timeout);
    EXPECT_FALSE(again.say.empty()) << toString(setup.state);  // asked once more
    EXPECT_EQ(again.state, setup.state);
    const DialogStep gone = w.dialog.tick(t + 2 * setup.timeout);
    EXPECT_TRUE(gone.ended) << toString(setup.state);
    EXPECT_EQ(gone.state, DialogState::Ended);
    EXPECT_FALSE(w.dialog.active());
  }
}

TEST(DialogManager, TheWholeDialogIsCapped) {
  World w;
  w.dialog.start(kT0);
  TimeMs t = kT0;
  DialogStep s;
  for (int i = 0; i < 1000 && w.dialog.active(); ++i)
    s = w.dialog.hear(i % 2 ? "yes" : "what are you doing", t += 5 * kSecondMs);
  EXPECT_FALSE(w.dialog.active());
  EXPECT_LE(t - kT0, DialogOptions{}.max_dialog + 5 * kSecondMs);
}

// Pressing Speak again and again (each press starts the dialog over), or letting each dialog
// end and starting the next at once, does not keep the robot in dialog past the cap: a session
// counts from its first press; once capped, the robot starts no dialog for rest_after_cap.
TEST(DialogManager, RestartingTheDialogCannotHoldTheRobotPastTheCap) {
  const DialogOptions o;
  for (const bool let_it_end : {false, true}) {
    World w;
    TimeMs t = kT0;
    TimeMs in_dialog = 0;
    DialogStep capped_step;
    const auto note = [&](const DialogStep& step) {
      if (says(step, "I have to get back to my task now")) capped_step = step;
    };
    for (int press = 0; press < 200; ++press) {
      note(w.dialog.start(t));
      if (!w.dialog.active()) break;
      if (let_it_end) {
        while (w.dialog.active()) note(w.dialog.tick(t += kSecondMs)), in_dialog += kSecondMs;  // silent: it times out
        t += 5 * kSecondMs;  // and the next press comes soon after
      } else {
        t += 10 * kSecondMs;  // a press every 10 s, the dialog never allowed to end
        in_dialog += 10 * kSecondMs;
      }
    }
    EXPECT_FALSE(w.dialog.active()) << (let_it_end ? "ending" : "restarting");
    EXPECT_LE(in_dialog, o.max_dialog + 10 * kSecondMs) << (let_it_end ? "ending" : "restarting");
    EXPECT_TRUE(capped_step.ended) << "the cap was never reached";
    const TimeMs capped = t;
    // Resting: a press or words start nothing, and the robot says so.
    const DialogStep refused = w.dialog.start(capped + kSecondMs);
    EXPECT_FALSE(w.dialog.active());
    EXPECT_TRUE(refused.ended);
    EXPECT_TRUE(says(refused, "I have to finish my task first"));
    w.dialog.hear("what are you doing", capped + 2 * kSecondMs);
    EXPECT_FALSE(w.dialog.active());
    // After the rest a new session starts as always.
    EXPECT_TRUE(says(w.dialog.start(capped + o.rest_after_cap), "Hello, what can I do for you?"));
    EXPECT_TRUE(w.dialog.active());
  }
}

TEST(DialogManager, DialogsFarApartAreSessionsOfTheirOwn) {
  World w;
  TimeMs t = kT0;
  for (int i = 0; i < 20; ++i) {  // 20 dialogs of ~40 s each, a minute apart: 13 min in all
    w.dialog.start(t);
    ASSERT_TRUE(w.dialog.active()) << i;
    while (w.dialog.active()) w.dialog.tick(t += kSecondMs);
    t += kMinuteMs;
  }
}

TEST(DialogManager, GarbageEndsAfterTooManyMisunderstandings) {
  World w;
  w.dialog.start(kT0);
  DialogStep s = w.dialog.hear("blorp zzz", kT0 + 1);
  EXPECT_EQ(s.state, DialogState::Listening);
  EXPECT_TRUE(says(s, "Sorry, I did not understand"));
  w.dialog.hear("%%%###", kT0 + 2);
  s = w.dialog.hear("\xff\xfe\xfd", kT0 + 3);
  EXPECT_TRUE(s.ended);
  EXPECT_TRUE(w.agent.bookings.empty());
}

TEST(DialogManager, EmptyHugeAndNonAsciiInputsInEveryState) {
  std::string huge;
  while (huge.size() < 100 * 1024) huge += "zq\xc3\xa9 ";
  const std::vector<std::string> nasty{"", huge, "日本語", std::string(100 * 1024, '\0'), "\xc3"};
  const std::vector<std::vector<std::string>> reach{
      {}, {"go to the meeting room"}, {"go to the meeting room", "no"}, {"go"}, {"what are you doing"}, {"cancel"}};
  for (const auto& path : reach)
    for (const auto& input : nasty) {
      World w;
      w.dialog.start(kT0);
      TimeMs t = kT0;
      for (const auto& in : path) w.dialog.hear(in, t += 1);
      const DialogState before = w.dialog.state();
      const DialogStep s = w.dialog.hear(input, t += 1);
      EXPECT_TRUE(s.ended || s.state == before) << toString(before);
      for (const auto& said : s.say) EXPECT_LT(said.size(), 2000u);
      EXPECT_TRUE(w.agent.bookings.empty());
      // However it went, time always gets the robot out.
      for (int i = 0; i < 4 && w.dialog.active(); ++i) w.dialog.tick(t += 60 * kSecondMs);
      EXPECT_FALSE(w.dialog.active());
    }
}

TEST(DialogManager, HearingWithoutStartStartsADialog) {
  World w;
  DialogStep s = w.dialog.hear("go to room 7412", kT0);
  EXPECT_EQ(s.say, (std::vector<std::string>{"May I have your name?"}));
  s = w.dialog.hear("Alex", kT0 + 1);
  EXPECT_TRUE(says(s, "Going to Room 7412."));
  EXPECT_EQ(s.state, DialogState::AnythingElse);
  EXPECT_EQ(w.agent.bookings.size(), 1u);
}

TEST(DialogManager, PathPassesThroughUnderstandingActingReplying) {
  World w;
  w.meet(kT0);
  const DialogStep s = w.dialog.hear("go to 7412", kT0 + 1);
  EXPECT_EQ(s.path, (std::vector<DialogState>{DialogState::Understanding, DialogState::Acting, DialogState::Replying,
                                              DialogState::AnythingElse}));
  EXPECT_EQ(s.say, (std::vector<std::string>{"Going to Room 7412.", "Anything else I can do for you?"}));
}

TEST(DialogManager, AsksForAMissingDestinationAndObject) {
  World w;
  w.meet(kT0);
  DialogStep s = w.dialog.hear("go", kT0 + 1);
  EXPECT_EQ(s.state, DialogState::AskingSlot);
  EXPECT_EQ(w.dialog.question().slot, Slot::Destination);
  s = w.dialog.hear("to room 7412 please", kT0 + 2);
  EXPECT_TRUE(says(s, "Going to Room 7412."));

  w.dialog.hear("bring something from 7401 to 7402", kT0 + 3);
  ASSERT_EQ(w.agent.bookings.size(), 2u);  // "something" is the object
  w.dialog.hear("bring from room 7401 to room 7402", kT0 + 4);
  EXPECT_EQ(w.dialog.question().slot, Slot::Object);
  s = w.dialog.hear("the stapler", kT0 + 5);
  ASSERT_EQ(w.agent.bookings.size(), 3u);
  EXPECT_EQ(w.agent.bookings[2].task.object, "stapler");
  EXPECT_EQ(w.agent.bookings[2].task.start_location, "7401");
  EXPECT_TRUE(says(s, "Bringing the stapler from Room 7401 to Room 7402."));
}

TEST(DialogManager, MessageToAPersonGoesToTheirOffice) {
  World w;
  w.meet(kT0);
  DialogStep s = w.dialog.hear("tell Manuela Veloso that the meeting moved", kT0 + 1);
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  EXPECT_EQ(w.agent.bookings[0].task.type, TaskType::DeliverMessage);
  EXPECT_EQ(w.agent.bookings[0].task.destination, "7401");
  EXPECT_EQ(w.agent.bookings[0].task.message, "the meeting moved");
  s = w.dialog.hear("tell brian", kT0 + 2);
  EXPECT_EQ(w.dialog.question().slot, Slot::Message);
  s = w.dialog.hear("Lunch is ready", kT0 + 3);
  EXPECT_EQ(s.state, DialogState::Confirming);  // "brian" alone is only probably Brian Coltin
  EXPECT_TRUE(says(s, "The message is for Brian Coltin, Room 7402, is that correct?"));
  w.dialog.hear("yes", kT0 + 4);
  ASSERT_EQ(w.agent.bookings.size(), 2u);
  EXPECT_EQ(w.agent.bookings[1].task.message, "Lunch is ready");
}

TEST(DialogManager, EscortStartsWhereTheRobotIs) {
  World w;
  w.meet(kT0);
  w.dialog.hear("take me to room 7401", kT0 + 1);
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  const Task& t = w.agent.bookings[0].task;
  EXPECT_EQ(t.type, TaskType::DeliverObject);
  EXPECT_EQ(t.start_location, "7420");
  EXPECT_EQ(t.destination, "7401");
  EXPECT_EQ(t.object, kEscortObject);
  EXPECT_FALSE(validateTask(t, w.map(), kT0 + 1));
}

TEST(DialogManager, MultiObjectDeliverBooksStops) {
  World w;
  w.meet(kT0);
  const DialogStep s = w.dialog.hear("take the stapler to 7401 and the mug to 7402", kT0 + 1);
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  const Task& t = w.agent.bookings[0].task;
  EXPECT_EQ(t.type, TaskType::MultiObjectDeliver);
  ASSERT_EQ(t.stops.size(), 4u);
  EXPECT_EQ(t.stops[0], (TaskStop{"7420", StopAction::Pickup, "stapler"}));
  EXPECT_EQ(t.stops[3], (TaskStop{"7402", StopAction::Dropoff, "mug"}));
  EXPECT_TRUE(says(s, "Delivering the stapler to Room 7401 and the mug to Room 7402."));
  EXPECT_FALSE(validateTask(t, w.map(), kT0 + 1));
}

TEST(DialogManager, RejectedConfirmationOffersOtherCandidatesThenLearns) {
  World w;
  w.meet(kT0);
  w.dialog.hear("go to the meeting room", kT0 + 1);
  ASSERT_EQ(w.dialog.state(), DialogState::Confirming);
  DialogStep s = w.dialog.hear("no", kT0 + 2);
  ASSERT_EQ(s.state, DialogState::Choosing);
  EXPECT_EQ(w.dialog.question().options.front(), "7410");
  s = w.dialog.hear("yes", kT0 + 3);
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  EXPECT_EQ(w.agent.bookings[0].task.destination, "7410");
}

TEST(DialogManager, UnknownPlaceIsAskedForAndLearnedForNextTime) {
  World w;
  w.meet(kT0);
  DialogStep s = w.dialog.hear("go to the lounge", kT0 + 1);
  ASSERT_EQ(w.dialog.question().slot, Slot::PlaceOf);
  EXPECT_TRUE(says(s, "I do not know where \u201Cthe lounge\u201D is."));
  s = w.dialog.hear("it is room 7404", kT0 + 2);
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  EXPECT_EQ(w.agent.bookings[0].task.destination, "7404");
  EXPECT_TRUE(says(s, "Going to \u201Cthe lounge\u201D, Room 7404."));
  // Learned: a new dialog books it without a question.
  w.dialog.hear("no", kT0 + 3);
  s = w.dialog.hear("go to the lounge", kT0 + 10 * kSecondMs);
  EXPECT_EQ(s.path.front(), DialogState::Listening);
  EXPECT_EQ(s.say, (std::vector<std::string>{"May I have your name?"})) << "a new dialog: a new speaker";
  w.dialog.hear("Alex", kT0 + 11 * kSecondMs);
  EXPECT_EQ(w.agent.bookings.size(), 2u);
}

TEST(DialogManager, ConfirmedPhraseIsNotAskedAgain) {
  World w;
  w.meet(kT0);
  EXPECT_EQ(w.dialog.hear("go to the meeting room", kT0 + 1).state, DialogState::Confirming);
  w.dialog.hear("yes", kT0 + 2);
  const DialogStep s = w.dialog.hear("go to the meeting room", kT0 + 3);
  EXPECT_EQ(s.state, DialogState::AnythingElse);
  EXPECT_EQ(w.agent.bookings.size(), 2u);
}

TEST(DialogManager, ANewRequestIsHeardWhateverIsPending) {
  World w;
  w.dialog.start(kT0);
  w.dialog.hear("go to the meeting room", kT0 + 1);
  ASSERT_EQ(w.dialog.state(), DialogState::Confirming);
  DialogStep s = w.dialog.hear("what are you doing", kT0 + 2);
  EXPECT_TRUE(says(s, "I am free."));
  w.dialog.hear("cancel", kT0 + 3);
  w.agent.robot.current = testing::goTo("7405", "Manuela Veloso", kT0);
  w.dialog.hear("cancel your task", kT0 + 4);
  ASSERT_EQ(w.dialog.question().slot, Slot::UserName);
  s = w.dialog.hear("go to 7412", kT0 + 5);
  EXPECT_EQ(w.dialog.question().slot, Slot::UserName) << "the booker's name, now";
  s = w.dialog.hear("Adam Smith", kT0 + 6);
  EXPECT_EQ(w.agent.bookings.size(), 1u);
  EXPECT_TRUE(says(s, "Going to Room 7412."));
}

TEST(DialogManager, NBestInput) {
  World w;
  w.meet(kT0);
  const DialogStep s = w.dialog.hear(std::vector<Hypothesis>{{"goat to 7412", 0.6}, {"go to 7412", 0.5}}, kT0 + 1);
  EXPECT_TRUE(says(s, "Going to Room 7412."));
}

TEST(DialogManager, EndsOnNoOrThanks) {
  World w;
  w.meet(kT0);
  w.dialog.hear("go to 7412", kT0 + 1);
  DialogStep s = w.dialog.hear("no thanks", kT0 + 2);
  EXPECT_TRUE(s.ended);
  w.dialog.start(kT0 + 3);
  s = w.dialog.hear("thank you", kT0 + 4);
  EXPECT_TRUE(s.ended);
  EXPECT_TRUE(says(s, "You are welcome"));
}

TEST(DialogManager, ABookingIsOwnedByTheBookerWhoseNameTheRobotAsks) {
  World w;
  w.dialog.start(kT0);
  DialogStep s = w.dialog.hear("go to room 7412", kT0 + 1);
  EXPECT_EQ(s.state, DialogState::AskingSlot);
  EXPECT_EQ(w.dialog.question().slot, Slot::UserName);
  EXPECT_TRUE(w.agent.bookings.empty()) << "booked before the booker said who they are";
  s = w.dialog.hear("Ana Lima", kT0 + 2);
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  EXPECT_EQ(w.agent.bookings[0].task.owner_name, "Ana Lima");
  // The name holds for the rest of the conversation.
  w.dialog.hear("go to room 7401", kT0 + 3);
  ASSERT_EQ(w.agent.bookings.size(), 2u);
  EXPECT_EQ(w.agent.bookings[1].task.owner_name, "Ana Lima");
}

// The issue's conversation: a cancel refused for one name, then the owner's name in the same
// conversation cancels; the refused name is never tried again.
TEST(DialogManager, ACancelRefusedForOneNameAsksAgainAndTheOwnerCancels) {
  World w;
  w.agent.robot.current = testing::goTo("7405", "Adam Smith", kT0 + kMinuteMs);
  w.dialog.start(kT0);
  w.dialog.hear("cancel your task", kT0 + 1);
  DialogStep s = w.dialog.hear("Brian", kT0 + 2);
  EXPECT_EQ(s.say,
            (std::vector<std::string>{"Sorry, I cannot cancel the task for you.", "Anything else I can do for you?"}));
  s = w.dialog.hear("cancel your task", kT0 + 3);
  EXPECT_EQ(s.say, (std::vector<std::string>{"May I have your name?"}));
  s = w.dialog.hear("Adam Smith", kT0 + 4);
  EXPECT_EQ(s.say, (std::vector<std::string>{"Task has been cancelled. Anything else I can do for you?"}));
  EXPECT_EQ(w.agent.cancel_requests, (std::vector<std::string>{"Brian", "Adam Smith"}));
  EXPECT_FALSE(w.agent.robot.current);
}

TEST(DialogManager, TimeGoingBackwardsDoesNotBreakTimeouts) {
  World w;
  w.dialog.start(kT0);
  w.dialog.tick(kT0 - 100000);
  EXPECT_TRUE(w.dialog.active());
  w.dialog.tick(kT0 + 60 * kSecondMs);
  w.dialog.tick(kT0 + 120 * kSecondMs);
  EXPECT_FALSE(w.dialog.active());
}

TEST(DialogOptionsTest, InvalidOptionsAreRejected) {
  DialogOptions o;
  o.confirm_timeout = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

// The server's dialog policy "pin": asked for after the name, said in words or digits, tried
// once; a wrong one is refused and the PIN is not kept.
// A robot on Manuela's task, the server wanting her PIN 4711; a passer-by asked to cancel and
// gave her name: the dialog's answer to that.
DialogStep cancelAsManuela(World& w) {
  w.agent.owner_pin = "4711";
  w.agent.robot.current = testing::goTo("7405", "Manuela Veloso", kT0 + kMinuteMs);
  w.dialog.start(kT0);
  w.dialog.hear("cancel your task", kT0 + 1);
  return w.dialog.hear("Manuela Veloso", kT0 + 2);
}

TEST(DialogManagerPin, TheRobotAsksForThePinTheServerWantsAndCancelsWithIt) {
  World w;
  DialogStep s = cancelAsManuela(w);
  EXPECT_EQ(s.say, (std::vector<std::string>{"Please tell me your PIN."}));
  EXPECT_EQ(w.dialog.question().slot, Slot::Pin);
  s = w.dialog.hear("hm", kT0 + 3);  // no digits: asked again
  EXPECT_EQ(w.dialog.question().slot, Slot::Pin);
  s = w.dialog.hear("four seven one 1", kT0 + 4);
  EXPECT_EQ(s.say, (std::vector<std::string>{"Task has been cancelled. Anything else I can do for you?"}));
  EXPECT_FALSE(w.agent.robot.current);
  EXPECT_EQ(w.agent.cancel_pins, (std::vector<std::string>{"", "4711"}));
}

TEST(DialogManagerPin, AWrongPinIsRefusedAndNotAskedAgain) {
  World w;
  cancelAsManuela(w);
  const DialogStep s = w.dialog.hear("1 2 3 4", kT0 + 3);
  EXPECT_EQ(s.say,
            (std::vector<std::string>{"Sorry, I cannot cancel the task for you.", "Anything else I can do for you?"}));
  ASSERT_TRUE(w.agent.robot.current);
  // A second cancel in the same dialog asks whose task it is and for the PIN afresh: neither
  // the name nor the wrong PIN was kept.
  DialogStep again = w.dialog.hear("cancel your task", kT0 + 4);
  EXPECT_EQ(again.say, (std::vector<std::string>{"May I have your name?"}));
  again = w.dialog.hear("Manuela Veloso", kT0 + 5);
  EXPECT_EQ(again.say, (std::vector<std::string>{"Please tell me your PIN."}));
  EXPECT_EQ(w.agent.cancel_pins, (std::vector<std::string>{"", "1234", ""}));
}

}  // namespace
}  // namespace cobot::dialog
