#include "common/task.h"

#include <gtest/gtest.h>

#include <limits>
#include <tuple>

namespace cobot {
namespace {

Map smallMap() {
  Place meeting{"7405", "Meeting room 7405", {"the meeting room"}, PlaceKind::MeetingRoom, "", {1, 1, 0}};
  Place office{"7412", "Office 7412", {}, PlaceKind::Office, "Manuela Veloso", {5, 1, 0}};
  Place kitchen{"kitchen", "Kitchen", {"the kitchen"}, PlaceKind::Kitchen, "", {9, 1, 0}};
  return Map("test", {{{0, 0}, {10, 0}}}, {meeting, office, kitchen});
}

constexpr TimeMs kNow = 1'800'000'000'000;

Task goTo() {
  Task t;
  t.type = TaskType::GoToLocation;
  t.destination = "the meeting room";
  t.window_start = kNow;
  t.window_end = kNow + 30 * kMinuteMs;
  t.owner_name = "Adam";
  t.owner_email = "adam@example.org";
  return t;
}

std::string fieldOf(const Task& t) {
  auto e = validateTask(t, smallMap(), kNow);
  return e ? e->field : "";
}

TEST(TaskValidation, AcceptsGoodTasksOfEveryType) {
  const Map map = smallMap();
  Task go = goTo();
  EXPECT_FALSE(validateTask(go, map, kNow));

  Task deliver = goTo();
  deliver.type = TaskType::DeliverObject;
  deliver.start_location = "7412";
  deliver.object = "stapler";
  EXPECT_FALSE(validateTask(deliver, map, kNow));

  Task message = goTo();
  message.type = TaskType::DeliverMessage;
  message.message = "The meeting moved to 3 pm.";
  EXPECT_FALSE(validateTask(message, map, kNow));

  Task tele = goTo();
  tele.type = TaskType::Telepresence;
  EXPECT_FALSE(validateTask(tele, map, kNow));

  Task multi = goTo();
  multi.type = TaskType::MultiObjectDeliver;
  multi.destination.clear();
  multi.stops = {{"kitchen", StopAction::Pickup, "coffee"}, {"Room 7412", StopAction::Dropoff, "coffee"}};
  EXPECT_FALSE(validateTask(multi, map, kNow));
}

TEST(TaskValidation, NamesTheOffendingField) {
  Task t = goTo();
  t.type = static_cast<TaskType>(42);
  EXPECT_EQ(fieldOf(t), "task_type");

  t = goTo();
  t.destination.clear();
  EXPECT_EQ(fieldOf(t), "destination");

  t = goTo();
  t.destination = "Room 9999";
  auto e = validateTask(t, smallMap(), kNow);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field, "destination");
  EXPECT_NE(e->reason.find("unknown place 'Room 9999'"), std::string::npos);

  t = goTo();
  t.window_end = t.window_start - 1;
  EXPECT_EQ(fieldOf(t), "end_time");

  t = goTo();
  t.window_start = kNow - 2 * kHourMs;
  t.window_end = kNow - kHourMs;
  e = validateTask(t, smallMap(), kNow);
  ASSERT_TRUE(e);
  EXPECT_NE(e->reason.find("in the past"), std::string::npos);

  t = goTo();
  t.type = TaskType::DeliverMessage;
  t.message = std::string(5000, 'x');
  e = validateTask(t, smallMap(), kNow);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field, "message");
  EXPECT_NE(e->reason.find("too long"), std::string::npos);

  t = goTo();
  t.type = TaskType::DeliverObject;
  t.start_location = "7412";
  EXPECT_EQ(fieldOf(t), "object_name");

  t = goTo();
  t.owner_name.clear();
  EXPECT_EQ(fieldOf(t), "owner_name");

  t = goTo();
  t.owner_email = "not an email";
  EXPECT_EQ(fieldOf(t), "owner_email");

  t = goTo();
  t.priority = 11;
  EXPECT_EQ(fieldOf(t), "priority");

  t = goTo();
  t.owner_name = "bad\xff\xfe";
  EXPECT_EQ(fieldOf(t), "owner_name");

  t = goTo();
  t.type = TaskType::MultiObjectDeliver;
  t.stops = {{"kitchen", StopAction::Pickup, "coffee"}, {"nowhere", StopAction::Dropoff, "coffee"}};
  EXPECT_EQ(fieldOf(t), "stops[1].place");

  // Texts a type does not need are stored and shown all the same: checked all the same.
  t = goTo();
  t.start_location = "\xED\xA0\x80";  // a surrogate
  EXPECT_EQ(fieldOf(t), "start_location");
  t = goTo();
  t.stops = {{"kitchen", StopAction::Pickup, "coffee"}};
  EXPECT_EQ(fieldOf(t), "stops");
}

TEST(TaskValidation, WindowsOutsideTheSaneRangeAreRefused) {
  for (auto [start, end, field] : {std::tuple{std::numeric_limits<TimeMs>::min(), kNow + kHourMs, "start_time"},
                                   {kNow, std::numeric_limits<TimeMs>::max(), "end_time"},
                                   {TimeMs{0}, kNow + kHourMs, "start_time"},
                                   {kNow, kLatestTime, "end_time"}}) {
    Task t = goTo();
    t.window_start = start;
    t.window_end = end;
    const auto e = validateTask(t, smallMap(), kNow);
    ASSERT_TRUE(e) << field;
    EXPECT_EQ(e->field, field);
    EXPECT_NE(e->reason.find("out of range"), std::string::npos) << e->reason;
  }
  Task unset = goTo();
  unset.window_start = unset.window_end = 0;
  EXPECT_EQ(checkWindowTimes(unset, true), std::nullopt);
  EXPECT_EQ(checkWindowTimes(unset)->field, "start_time");
}

TEST(TaskValidation, CanonicalizesPlaceNames) {
  Task t = goTo();
  t.type = TaskType::DeliverObject;
  t.start_location = "the kitchen";
  t.object = "mug";
  canonicalizePlaces(t, smallMap());
  EXPECT_EQ(t.destination, "7405");
  EXPECT_EQ(t.start_location, "kitchen");
  EXPECT_EQ(placesOf(t), (std::vector<std::string>{"kitchen", "7405"}));
}

TEST(TaskModel, ParsesTypeNamesAndShortForms) {
  EXPECT_EQ(parseTaskType("GoToLocation"), TaskType::GoToLocation);
  EXPECT_EQ(parseTaskType("go-to-location"), TaskType::GoToLocation);
  EXPECT_EQ(parseTaskType("deliver"), TaskType::DeliverObject);
  EXPECT_EQ(parseTaskType("MULTI"), TaskType::MultiObjectDeliver);
  EXPECT_FALSE(parseTaskType("fly"));
  for (TaskType t : kAllTaskTypes) EXPECT_EQ(parseTaskType(toString(t)), t);
  EXPECT_EQ(parseTaskStatus("cancelled"), TaskStatus::Cancelled);
  EXPECT_TRUE(isTerminal(TaskStatus::Failed));
  EXPECT_FALSE(isTerminal(TaskStatus::Active));
}

}  // namespace
}  // namespace cobot
