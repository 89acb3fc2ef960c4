// The website's pure cores: reading API bodies into core requests (shape and types only, each
// problem naming its field), the session table, and the live fan-out to browsers.
#include "server/web/api.h"
#include "server/web/live.h"
#include "server/web/sessions.h"

#include <gtest/gtest.h>

#include <set>

namespace cobot::web {
namespace {

using namespace std::chrono_literals;
constexpr TimeMs kNow = 1'767'603'600'000;

json parsed(const std::string& text) { return std::get<json>(parseBody(text)); }
std::string fieldOf(const std::variant<BookingRequest, ApiError>& r) {
  return std::holds_alternative<ApiError>(r) ? std::get<ApiError>(r).field : "";
}

TEST(WebApiParse, GarbageAndNonObjectsNameTheBody) {
  for (const char* text : {"", "{", "[1]", "\"x\"", "nul", "{\"a\":}"}) {
    auto r = parseBody(text);
    ASSERT_TRUE(std::holds_alternative<ApiError>(r)) << text;
    EXPECT_EQ(std::get<ApiError>(r).field, "body");
    EXPECT_EQ(std::get<ApiError>(r).http, 400);
  }
}

TEST(WebApiParse, ABookingTakesEveryFieldAndDefaultsTheWindowAndOwner) {
  auto r = parseBooking(parsed(R"({"type":"deliver","from":"kitchen","to":"7405","object":"tea","priority":3,
                                   "start":"+10m","mode":"window","email":"a@example.org"})"),
                        kNow, "Alice");
  ASSERT_TRUE(std::holds_alternative<BookingRequest>(r));
  const auto& b = std::get<BookingRequest>(r);
  EXPECT_EQ(b.task.type, TaskType::DeliverObject);
  EXPECT_EQ(b.task.start_location, "kitchen");
  EXPECT_EQ(b.task.owner_name, "Alice");
  EXPECT_EQ(b.task.priority, 3);
  EXPECT_EQ(b.task.window_start, kNow + 10 * kMinuteMs);
  EXPECT_EQ(b.task.window_end, kNow + 70 * kMinuteMs);
  auto multi =
      parseBooking(parsed(R"({"type":"MultiObjectDeliver","stops":[{"action":"pickup","place":"a","object":"x"},
                                       {"action":"dropoff","place":"b"}],"mode":"after_current","robot":"cobot1",
                                       "start":1767603700000,"end":"2026-01-05T10:00Z"})"),
                   kNow, "Alice");
  ASSERT_TRUE(std::holds_alternative<BookingRequest>(multi));
  const auto& m = std::get<BookingRequest>(multi);
  ASSERT_EQ(m.task.stops.size(), 2u);
  EXPECT_EQ(m.task.stops[1].action, StopAction::Dropoff);
  EXPECT_EQ(m.mode, BookingMode::AfterCurrent);
  EXPECT_EQ(m.task.window_start, 1767603700000);
  EXPECT_EQ(m.task.window_end, kNow + kHourMs);
}

TEST(WebApiParse, WrongTypesNameTheirField) {
  EXPECT_EQ(fieldOf(parseBooking(parsed(R"({"to":"7405"})"), kNow, "a")), "type");
  EXPECT_EQ(fieldOf(parseBooking(parsed(R"({"type":"GoToLocation","to":["7405"]})"), kNow, "a")), "to");
  EXPECT_EQ(fieldOf(parseBooking(parsed(R"({"type":"GoToLocation","priority":1.5})"), kNow, "a")), "priority");
  EXPECT_EQ(fieldOf(parseBooking(parsed(R"({"type":"GoToLocation","start":{}})"), kNow, "a")), "start");
  EXPECT_EQ(fieldOf(parseBooking(parsed(R"({"type":"GoToLocation","mode":"now"})"), kNow, "a")), "robot");
  EXPECT_EQ(fieldOf(parseBooking(parsed(R"({"type":"MultiObjectDeliver","stops":[{"place":"a"}]})"), kNow, "a")),
            "action");
  EXPECT_EQ(
      fieldOf(parseBooking(
          parsed(
              R"({"type":"MultiObjectDeliver","stops":[{"action":"pickup","place":"a"},{"action":"x","place":"b"}]})"),
          kNow, "a")),
      "stops[1].action");
  // What values mean is left to the server: an unknown place passes here.
  EXPECT_EQ(fieldOf(parseBooking(parsed(R"({"type":"GoToLocation","to":"Room 9999"})"), kNow, "a")), "");
}

TEST(WebApiParse, RepliesMapToHttpStatuses) {
  EXPECT_FALSE(errorOf(ReplyStatus::Success, ""));
  EXPECT_EQ(errorOf(ReplyStatus::Invalid, "r", "destination")->http, 422);
  EXPECT_EQ(errorOf(ReplyStatus::Invalid, "r", "destination")->body()["error"]["field"], "to");
  EXPECT_EQ(errorOf(ReplyStatus::Invalid, "r", "destination")->body()["error"]["server_field"], "destination");
  EXPECT_EQ(apiField("stops[2].object_name"), "stops[2].object");
  EXPECT_EQ(apiField("priority"), "priority");
  EXPECT_EQ(errorOf(ReplyStatus::Infeasible, "r")->http, 409);
  EXPECT_EQ(errorOf(ReplyStatus::Unauthorized, "r")->http, 403);
  EXPECT_EQ(errorOf(ReplyStatus::NotFound, "r")->http, 404);
  EXPECT_EQ(errorOf(ReplyStatus::Error, "r")->http, 502);
  EXPECT_EQ(noServer().http, 503);
  EXPECT_EQ(parseTaskId("12"), 12);
  for (const char* bad : {"", "0", "-1", "1x", "99999999999999999999", "+3"}) EXPECT_FALSE(parseTaskId(bad)) << bad;
}

TEST(WebApiParse, DumpNeverThrowsOnBadUtf8) { EXPECT_NO_THROW(dump(json{{"a", std::string("\xff\xfe")}})); }

TEST(WebSessions, CreateFindExpireAndRemove) {
  SessionTable table(60s, 2);
  const auto t0 = SessionTable::Clock::now();
  const Session a = table.create("tok-a", "Alice", false, 0, t0);
  EXPECT_EQ(a.id.size(), 64u);
  EXPECT_EQ(a.csrf.size(), 64u);
  EXPECT_NE(a.id, a.csrf);
  ASSERT_TRUE(table.find(a.id, t0 + 30s));
  EXPECT_EQ(table.find(a.id, t0 + 30s)->token, "tok-a");
  EXPECT_FALSE(table.find("nope", t0));
  // Idle too long: gone.
  EXPECT_FALSE(table.find(a.id, t0 + 200s));
  const Session b = table.create("tok-b", "Bob", false, 0, t0);
  const Session c = table.create("tok-c", "Carol", false, 0, t0 + 1s);
  table.find(b.id, t0 + 2s);
  const Session d = table.create("tok-d", "Dave", false, 0, t0 + 3s);  // full: the least recently used (c) goes
  EXPECT_TRUE(table.find(b.id, t0 + 4s));
  EXPECT_FALSE(table.find(c.id, t0 + 4s));
  EXPECT_TRUE(table.find(d.id, t0 + 4s));
  EXPECT_EQ(table.remove(d.id)->user, "Dave");
  EXPECT_FALSE(table.remove(d.id));
  EXPECT_EQ(table.size(), 1u);
}

TEST(WebSessions, SecretsAreRandomAndComparedWhole) {
  std::set<std::string> seen;
  for (int i = 0; i < 100; ++i) seen.insert(randomHex(16));
  EXPECT_EQ(seen.size(), 100u);
  EXPECT_TRUE(sameSecret("abc", "abc"));
  EXPECT_FALSE(sameSecret("abc", "abd"));
  EXPECT_FALSE(sameSecret("abc", "ab"));
  EXPECT_FALSE(sameSecret("", ""));
}

TEST(WebLive, ANewStreamStartsWithASnapshotThenGetsBatchedPoses) {
  LiveHub hub;
  RobotStatus s{.robot = "cobot1", .pose = {1, 2, 0}};
  hub.onStatus(s);
  auto sub = hub.subscribe(kNow);
  auto first = sub->next(0ms);
  ASSERT_TRUE(first);
  EXPECT_TRUE(first->starts_with("event: snapshot\ndata: "));
  EXPECT_TRUE(first->ends_with("\n\n"));
  EXPECT_NE(first->find("\"robot\":\"cobot1\""), std::string::npos);
  // Many statuses between ticks: one "poses" event carrying the latest of each.
  for (int i = 0; i < 10; ++i) hub.onStatus({.robot = "cobot1", .pose = {double(i), 0, 0}});
  hub.onStatus({.robot = "cobot2", .pose = {5, 5, 0}});
  hub.onPerson({"p1", {3, 3, 0}, "walking"});
  hub.tick(kNow);
  auto poses = sub->next(0ms);
  ASSERT_TRUE(poses);
  EXPECT_TRUE(poses->starts_with("event: poses\n"));
  EXPECT_NE(poses->find("\"x\":9.0"), std::string::npos) << *poses;
  EXPECT_NE(poses->find("cobot2"), std::string::npos);
  EXPECT_NE(poses->find("walking"), std::string::npos);
  EXPECT_FALSE(sub->next(0ms));
  // Nothing new: no poses, but a tick once a second.
  hub.tick(kNow + 100);
  EXPECT_FALSE(sub->next(0ms));
  hub.tick(kNow + 1100);
  auto tick = sub->next(0ms);
  ASSERT_TRUE(tick);
  EXPECT_TRUE(tick->starts_with("event: tick\n"));
}

TEST(WebLive, ARobotThatStoppedReportingIsMarkedUntilItReportsAgain) {
  LiveHub hub;
  hub.onStatus({.robot = "cobot1"});
  hub.onStatusLost("cobot1");
  auto sub = hub.subscribe(kNow);
  EXPECT_NE(sub->next(0ms)->find("\"reporting\":false"), std::string::npos);
  hub.onStatus({.robot = "cobot1"});
  hub.tick(kNow);
  EXPECT_NE(sub->next(0ms)->find("\"reporting\":true"), std::string::npos);
}

TEST(WebLive, SchedulesTasksAndTheServerAreSentAsTheyHappen) {
  LiveHub hub;
  auto a = hub.subscribe(kNow), b = hub.subscribe(kNow);
  a->next(0ms);
  b->next(0ms);
  hub.onSchedule({.robot = "cobot1", .revision = 2});
  hub.onSchedule({.robot = "cobot1", .revision = 1});  // older: dropped
  hub.onTaskChanged(7, "booked");
  hub.onServer(true, {"cobot1"}, kNow);
  hub.onServer(true, {"cobot1"}, kNow);  // no change: nothing sent
  hub.onServer(false, {}, kNow);
  for (auto* s : {a.get(), b.get()}) {
    EXPECT_TRUE(s->next(0ms)->starts_with("event: schedule\n"));
    EXPECT_TRUE(s->next(0ms)->starts_with("event: task\n"));
    EXPECT_NE(s->next(0ms)->find("\"up\":true"), std::string::npos);
    EXPECT_NE(s->next(0ms)->find("\"up\":false"), std::string::npos);
    EXPECT_FALSE(s->next(0ms));
  }
  EXPECT_EQ(hub.schedules().at(0).revision, 2);
  EXPECT_EQ(hub.subscribers(), 2u);
  b.reset();
  EXPECT_EQ(hub.subscribers(), 1u);
}

TEST(WebLive, ASlowStreamLosesItsOldestMessagesOnly) {
  LiveHub hub(4);
  auto slow = hub.subscribe(kNow);
  for (int i = 0; i < 10; ++i) hub.onTaskChanged(i, "booked");
  EXPECT_EQ(slow->dropped(), 7u);  // the snapshot and the first six
  EXPECT_NE(slow->next(0ms)->find("\"id\":6"), std::string::npos);
}

}  // namespace
}  // namespace cobot::web
