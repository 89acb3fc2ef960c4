#include "robot/dialog/request_handler.h"

#include "dialog_world.h"

#include <gtest/gtest.h>

namespace cobot::dialog {
namespace {

using testing::FakeAgent;
using testing::goTo;

constexpr TimeMs kNow = 1'800'000'000'000;

class RequestHandlerTest : public ::testing::Test {
 protected:
  GroundedRequest request(Intent action, std::string destination, std::string phrase = {}) {
    GroundedRequest r;
    r.action = action;
    r.task.type = TaskType::GoToLocation;
    r.task.destination = std::move(destination);
    r.destination_phrase = std::move(phrase);
    r.user = "Adam";
    return r;
  }
  Map map = testing::testMap();
  FakeAgent agent;
  RequestHandler handler{agent, map};
};

TEST_F(RequestHandlerTest, NowStartsNowAndSaysTaskToSpeech) {
  const Reply r = handler.handle(request(Intent::NewTaskNow, "7405", "the meeting room"), agent.robot, kNow);
  EXPECT_EQ(r.say, (std::vector<std::string>{"Going to \u201Cthe meeting room\u201D, Room 7405."}));
  ASSERT_EQ(agent.bookings.size(), 1u);
  const auto& b = agent.bookings[0];
  EXPECT_EQ(b.mode, BookingMode::Now);
  EXPECT_EQ(b.robot, "cobot1");
  EXPECT_EQ(b.task.window_start, kNow);
  EXPECT_GT(b.task.window_end, kNow);
  EXPECT_EQ(b.task.owner_name, "Adam");
}

TEST_F(RequestHandlerTest, LaterStartsWhenTheCurrentTaskEnds) {
  agent.robot.current = goTo("7401", "Manuela Veloso", kNow + 5 * kMinuteMs);
  const Reply r = handler.handle(request(Intent::NewTaskLater, "7412", "room 7412"), agent.robot, kNow);
  EXPECT_EQ(r.say, (std::vector<std::string>{"Going to Room 7412 after I finish my current task."}));
  ASSERT_EQ(agent.bookings.size(), 1u);
  EXPECT_EQ(agent.bookings[0].mode, BookingMode::AfterCurrent);
  EXPECT_EQ(agent.bookings[0].task.window_start, kNow + 5 * kMinuteMs);
}

TEST_F(RequestHandlerTest, LaterOnAnIdleRobotIsNow) {
  const Reply r = handler.handle(request(Intent::NewTaskLater, "7412"), agent.robot, kNow);
  EXPECT_EQ(r.say, (std::vector<std::string>{"Going to Room 7412."}));
  EXPECT_EQ(agent.bookings.at(0).mode, BookingMode::Now);
}

TEST_F(RequestHandlerTest, FailureIsThePapersSentence) {
  agent.refuse_all = true;
  const Reply r = handler.handle(request(Intent::NewTaskNow, "7405"), agent.robot, kNow);
  EXPECT_EQ(r.say, (std::vector<std::string>{"I am sorry I cannot schedule this task."}));
}

TEST_F(RequestHandlerTest, ATaskOfSomeoneWhoGaveNoNameIsNotBooked) {
  auto r = request(Intent::NewTaskNow, "7405");
  r.user.clear();
  EXPECT_EQ(handler.handle(r, agent.robot, kNow).say,
            (std::vector<std::string>{"I am sorry I cannot schedule this task."}));
  EXPECT_TRUE(agent.bookings.empty()) << "nobody could ever cancel a task without an owner";
}

TEST_F(RequestHandlerTest, InquiryDescribesTheCurrentTask) {
  EXPECT_EQ(handler.handle({Intent::Inquiry}, agent.robot, kNow).say, (std::vector<std::string>{"I am free."}));
  agent.robot.current = goTo("7405", "Manuela Veloso", kNow);
  EXPECT_EQ(handler.handle({Intent::Inquiry}, agent.robot, kNow).say,
            (std::vector<std::string>{"I am on my way to Room 7405."}));
  Task deliver;
  deliver.type = TaskType::DeliverObject;
  deliver.object = "mail";
  deliver.start_location = "7420";
  deliver.destination = "7412";
  agent.robot.current = deliver;
  EXPECT_EQ(handler.onMyWay(deliver, false), "to pick up the mail at Room 7420 for Room 7412");
  agent.robot.carrying = true;
  EXPECT_EQ(handler.handle({Intent::Inquiry}, agent.robot, kNow).say,
            (std::vector<std::string>{"I am on my way to deliver the mail to Room 7412."}));
}

TEST_F(RequestHandlerTest, CancelIsDecidedByTheAgent) {
  GroundedRequest cancel{Intent::CancelTask};
  cancel.user = "Brian Coltin";
  EXPECT_EQ(handler.handle(cancel, agent.robot, kNow).say,
            (std::vector<std::string>{"I am not doing any task right now."}));
  agent.robot.current = goTo("7405", "Manuela Veloso", kNow);
  const Reply refused = handler.handle(cancel, agent.robot, kNow);
  EXPECT_EQ(refused.say, (std::vector<std::string>{"Sorry, I cannot cancel the task for you."}));
  EXPECT_FALSE(refused.asked_anything_else);
  cancel.user = "Manuela Veloso";
  const Reply done = handler.handle(cancel, agent.robot, kNow);
  EXPECT_EQ(done.say, (std::vector<std::string>{"Task has been cancelled. Anything else I can do for you?"}));
  EXPECT_TRUE(done.asked_anything_else);
  EXPECT_EQ(agent.cancel_requests, (std::vector<std::string>{"Brian Coltin", "Manuela Veloso"}));
}

TEST_F(RequestHandlerTest, TaskToSpeechPerType) {
  Task t;
  t.type = TaskType::DeliverObject;
  t.object = "stapler";
  t.start_location = "7401";
  t.destination = "7420";
  EXPECT_EQ(handler.taskToSpeech(t, "7420", "7401"), "Bringing the stapler from Room 7401 to Room 7420");
  t.object = std::string(kEscortObject);
  EXPECT_EQ(handler.taskToSpeech(t, "the kitchen"), "Taking you to \u201Cthe kitchen\u201D, Room 7420");
  t.type = TaskType::DeliverMessage;
  EXPECT_EQ(handler.taskToSpeech(t, "Room 7420"), "Delivering your message to Room 7420");
  t.type = TaskType::MultiObjectDeliver;
  t.stops = {{"7420", StopAction::Pickup, "mug"},
             {"7401", StopAction::Dropoff, "mug"},
             {"elevator", StopAction::Dropoff, "cup"}};
  EXPECT_EQ(handler.taskToSpeech(t), "Delivering the mug to Room 7401 and the cup to Elevator");
}

}  // namespace
}  // namespace cobot::dialog
