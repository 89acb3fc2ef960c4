// Conversations that hold together across turns, end to end: `cobotctl say` continues its
// speaker's conversation (so an owner cancels with two calls), a refused name is not tried again
// in the same conversation, a second speaker waits for the first one's conversation to end,
// `cobotctl dialog` prints the reply to every line it was given, and a task booked by dialog
// belongs to the booker, who can cancel it. One fleet (cobot-server, cobot-sim, one cobot-robot)
// for all of them; each test leaves the robot out of dialog.
#include "tests/e2e/fleet_harness.h"

namespace cobot::e2e {
namespace {

using Lines = std::vector<std::string>;

const std::string kRobot = "cobot1";

class Conversation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fleet_ = new Fleet({.robots = {{kRobot, "lobby"}}, .rate = 10});
    ready_ = fleet_->ready();
  }
  static void TearDownTestSuite() {
    delete fleet_;
    fleet_ = nullptr;
  }
  // Each test starts with the robot out of dialog and past its speak gate's pause (a press or
  // words that would start a dialog are taken at most once a second, RobotConfig::speak): the
  // previous test's last words may be a moment ago.
  void SetUp() override {
    ASSERT_TRUE(ready_) << fleet_->logs();
    ASSERT_TRUE(fleet().until(
        [&] {
          const auto s = fleet().latestStatus(kRobot);
          return s && s->mode != RobotMode::InDialog;
        },
        fleet().simNow() + kMinuteMs))
        << fleet().logs();
    pause(4 * kSecondMs);
  }

  Fleet& fleet() { return *fleet_; }
  // Lets `ms` of fleet time pass: past the speak gate (1 s for anybody, 3 s per speaker).
  void pause(TimeMs ms) {
    const TimeMs until = fleet().simNow() + ms;
    fleet().until([&] { return fleet().simNow() > until; }, until + kSecondMs);
  }

  // `cobotctl say ROBOT TEXT --as SPEAKER [--new]`: exit 0 and what it printed.
  std::string say(const std::string& speaker, const std::string& text, bool fresh = false) {
    const auto r = cobotctl("say " + kRobot + " '" + text + "' --as " + speaker + (fresh ? " --new" : ""));
    EXPECT_EQ(r.code, 0) << r.out;
    return r.out;
  }

  // A GoToLocation for `owner` the robot is driving to.
  TaskId tripUnderWay(const std::string& owner) {
    const auto trip = fleet().book(windowTask(TaskType::GoToLocation, "7431", owner, "owner@example.org"),
                                   BookingMode::AfterCurrent, kRobot);
    EXPECT_TRUE(trip && trip->status == ReplyStatus::Success) << (trip ? trip->reason : "no reply");
    if (!trip) return 0;
    EXPECT_TRUE(runningOn(trip->task_id)) << fleet().logs();
    return trip->task_id;
  }
  bool runningOn(TaskId task) {
    return fleet().until(
        [&] {
          const auto s = fleet().latestStatus(kRobot);
          return s && s->current_task == task && s->mode == RobotMode::Executing;
        },
        fleet().simNow() + 2 * kMinuteMs);
  }
  std::optional<TaskStatus> statusOf(TaskId id) {
    const auto t = fleet().task(id);
    return t ? std::optional(t->status) : std::nullopt;
  }

  static Fleet* fleet_;
  static bool ready_;
};

Fleet* Conversation::fleet_ = nullptr;
bool Conversation::ready_ = false;

bool has(const std::string& out, const std::string& part) { return out.find(part) != std::string::npos; }

TEST_F(Conversation, TheOwnerCancelsThroughTwoSayCalls) {
  const TaskId trip = tripUnderWay("Adam Smith");
  const std::string asked = say("adam", "cancel your task");
  EXPECT_TRUE(has(asked, "cobot1: May I have your name?")) << asked;
  EXPECT_FALSE(has(asked, "Hello")) << "say pressed Speak\n" << asked;
  const std::string answered = say("adam", "Adam Smith");
  EXPECT_TRUE(has(answered, "cobot1: Task has been cancelled. Anything else I can do for you?"))
      << answered << fleet().logs();
  EXPECT_FALSE(has(answered, "May I have your name?")) << "the last call's reply printed again\n" << answered;
  EXPECT_EQ(statusOf(trip), TaskStatus::Cancelled);
  EXPECT_TRUE(has(say("adam", "no thanks"), "Goodbye"));
}

TEST_F(Conversation, AStrangersRefusalThenTheOwnersCancelInTheSameConversation) {
  const TaskId trip = tripUnderWay("Adam Smith");
  fleet().pressSpeak(kRobot);
  EXPECT_EQ(fleet().talk(kRobot, "cancel your task").say, (Lines{"May I have your name?"})) << fleet().logs();
  EXPECT_EQ(fleet().talk(kRobot, "Brian Coltin").say,
            (Lines{"Sorry, I cannot cancel the task for you.", "Anything else I can do for you?"}));
  // The refused name is not tried again: the robot asks.
  EXPECT_EQ(fleet().talk(kRobot, "cancel your task").say, (Lines{"May I have your name?"}));
  EXPECT_EQ(fleet().talk(kRobot, "Adam Smith").say, (Lines{"Task has been cancelled. Anything else I can do for you?"}))
      << fleet().logs();
  EXPECT_EQ(statusOf(trip), TaskStatus::Cancelled);
  EXPECT_TRUE(fleet().talk(kRobot, "No, thank you.").ended);
}

TEST_F(Conversation, TwoSpeakersTakeTurns) {
  EXPECT_TRUE(has(say("ann", "what are you doing"), "cobot1: I am free."));
  const std::string waiting = say("bob", "what are you doing");
  EXPECT_TRUE(has(waiting, "talking with someone else")) << waiting;
  EXPECT_FALSE(has(waiting, "I am free")) << waiting;
  // Ann's conversation goes on undisturbed, and ends.
  EXPECT_TRUE(has(say("ann", "no thanks"), "Goodbye"));
  pause(2 * kSecondMs);
  const std::string heard = say("bob", "what are you doing");
  EXPECT_TRUE(has(heard, "cobot1: I am free.")) << heard;
  EXPECT_TRUE(has(say("bob", "no thanks"), "Goodbye"));
}

TEST_F(Conversation, DialogWithPipedInputPrintsEveryReply) {
  const auto r =
      testing::runCommand("printf 'what are you doing\\nno thanks\\n' | " + (testing::binDir() / "cobotctl").string() +
                          " --timeout 20 dialog " + kRobot + " --as carol");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "cobot1: Hello, what can I do for you?")) << r.out;
  EXPECT_TRUE(has(r.out, "cobot1: I am free.")) << r.out;
  EXPECT_TRUE(has(r.out, "cobot1: Anything else I can do for you?")) << r.out;
  // The reply to the last line of input, before it exits.
  EXPECT_TRUE(has(r.out, "Goodbye")) << r.out;
}

TEST_F(Conversation, ATaskBookedByDialogIsCancelledByItsBooker) {
  EXPECT_TRUE(has(say("dana", "go to room 7431"), "cobot1: May I have your name?"));
  EXPECT_TRUE(has(say("dana", "Dana Scully"), "cobot1: Going to Room 7431."));
  EXPECT_TRUE(has(say("dana", "no thanks"), "Goodbye"));
  std::optional<Task> booked;
  for (const auto& t : fleet().tasks())
    if (t.destination == "7431" && !isTerminal(t.status)) booked = t;
  ASSERT_TRUE(booked) << fleet().logs();
  EXPECT_EQ(booked->owner_name, "Dana Scully");
  ASSERT_TRUE(runningOn(booked->id)) << fleet().logs();
  // Later, a new conversation: she asks the robot to cancel it.
  pause(4 * kSecondMs);
  const std::string asked = say("dana", "cancel your task", true);
  EXPECT_TRUE(has(asked, "cobot1: Hello, what can I do for you?")) << asked;
  EXPECT_TRUE(has(asked, "cobot1: May I have your name?")) << asked;
  EXPECT_TRUE(has(say("dana", "Dana Scully"), "Task has been cancelled")) << fleet().logs();
  EXPECT_EQ(statusOf(booked->id), TaskStatus::Cancelled);
  EXPECT_TRUE(has(say("dana", "no thanks"), "Goodbye"));
}

}  // namespace
}  // namespace cobot::e2e
