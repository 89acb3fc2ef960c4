// BookingService and Planner on the real default map and travel oracle, with a real store::TaskStore in
// a temporary file: the booking modes, preemption and carried objects, duplicate requests,
// infeasible windows, batches of bookings with one commit (and a commit that fails),
// authorized cancel with notices, robot events, lost robots, restore after reopening the
// store, and schedule publishing. No DDS, no clock: every call takes `now`.
#include "server/booking/booking_service.h"

#include "common/map.h"
#include "common/travel_oracle.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <memory>

namespace cobot::server {
namespace {

namespace fs = std::filesystem;

constexpr TimeMs kT0 = 1'800'000'000'000;  // 2027-01-15T08:00:00Z

const Map& defaultMap() {
  static const Map map = [] {
    auto loaded = loadMap(defaultMapPath());
    if (auto* error = std::get_if<MapError>(&loaded)) throw std::runtime_error(error->message());
    return std::get<Map>(std::move(loaded));
  }();
  return map;
}

const TravelOracle& oracle() {
  static const TravelOracle o(defaultMap());
  return o;
}

RobotState robotAt(const std::string& id, const std::string& place) {
  const Place* p = defaultMap().findPlace(place);
  if (!p) throw std::runtime_error("no place " + place);
  return RobotState{.id = id, .pose = p->pose};
}

Task go(const std::string& to, TimeMs start, TimeMs end, const std::string& owner = "Alice") {
  Task t;
  t.type = TaskType::GoToLocation;
  t.destination = to;
  t.window_start = start;
  t.window_end = end;
  t.owner_name = owner;
  t.owner_email = "alice@example.org";
  return t;
}

BookingRequest window(Task task, const std::string& request_id = {}) {
  return BookingRequest{.client_id = request_id.empty() ? "" : "test-client",
                        .request_id = request_id,
                        .mode = BookingMode::Window,
                        .robot = "",
                        .task = std::move(task)};
}

BookingRequest onRobot(BookingMode mode, const std::string& robot, Task task) {
  return BookingRequest{.mode = mode, .robot = robot, .task = std::move(task)};
}

TaskEvent event(const std::string& robot, TaskId id, TaskEventKind kind, TimeMs stamp) {
  return TaskEvent{.robot = robot, .task_id = id, .kind = kind, .stamp = stamp};
}

void removeDatabaseFiles(const fs::path& path) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(path.string() + suffix);
}

// Runs `sql` on a connection of its own to the database file, as another program would.
void execOn(const fs::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  const std::string message = error ? error : "";
  sqlite3_free(error);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK) << message;
}

// Makes every commit that includes a new task to `place` fail -- at COMMIT, not before: the
// task row adds a row that breaks a deferred foreign key.
void failCommitsOfTasksTo(const fs::path& path, const std::string& place) {
  execOn(path,
         "CREATE TABLE guard_parent (id INTEGER PRIMARY KEY);"
         "CREATE TABLE guard (parent INTEGER REFERENCES guard_parent(id) DEFERRABLE INITIALLY DEFERRED);"
         "CREATE TRIGGER refuse_place AFTER INSERT ON tasks WHEN NEW.destination = '" +
             place +
             "' "
             "BEGIN INSERT INTO guard (parent) VALUES (1); END;");
}

class BookingTest : public ::testing::Test {
 protected:
  BookingTest()
      : path_(fs::temp_directory_path() /
              ("cobot_booking_test_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".sqlite")) {
    removeDatabase();
    store_ = std::make_unique<store::TaskStore>(store::TaskStore::open(path_));
    store_->upsertUser({"Root", "root@example.org", store::UserRole::Administrator});
    store_->upsertUser({"Mallory", "mallory@example.org", store::UserRole::User});
  }
  ~BookingTest() override {
    service_.reset();
    store_.reset();
    removeDatabase();
  }
  void removeDatabase() { removeDatabaseFiles(path_); }

  BookingService& start(std::vector<RobotState> robots = {robotAt("cobot1", "elevator"), robotAt("cobot2", "lobby")}) {
    robots_ = robots;
    service_ = std::make_unique<BookingService>(oracle(), *store_, std::move(robots), options_);
    service_->restore(kT0);
    return *service_;
  }

  // Closes and reopens the database and starts a fresh service on it, as after a restart.
  BookingService& restart(TimeMs now) {
    service_.reset();
    store_.reset();
    store_ = std::make_unique<store::TaskStore>(store::TaskStore::open(path_));
    service_ = std::make_unique<BookingService>(oracle(), *store_, robots_, options_);
    service_->restore(now);
    return *service_;
  }

  Task stored(TaskId id) const {
    auto t = store_->getTask(id);
    EXPECT_TRUE(t) << "task " << id << " is not in the store";
    return t ? t->task : Task{};
  }

  // Task ids on `robot` in the order the latest published schedules give them.
  std::vector<TaskId> orderOn(const std::string& robot, TimeMs now) {
    for (const auto& s : service_->takeChangedSchedules(now)) latest_[s.robot] = s;
    std::vector<TaskId> ids;
    for (const auto& t : latest_[robot].tasks) ids.push_back(t.id);
    return ids;
  }

  bool hasEvent(TaskId id, const std::string& kind, const std::string& detail_part = {}) const {
    for (const auto& e : store_->events(id))
      if (e.kind == kind && e.detail.find(detail_part) != std::string::npos) return true;
    return false;
  }

  std::vector<store::Notice> notices() const { return store_->dueNotices(kT0 + 365 * 24 * kHourMs); }

  fs::path path_;
  std::unique_ptr<store::TaskStore> store_;
  ServiceOptions options_;
  std::vector<RobotState> robots_;
  std::unique_ptr<BookingService> service_;
  std::map<std::string, RobotSchedule> latest_;
};

// --- booking modes ------------------------------------------------------------------------

TEST_F(BookingTest, AWindowBookingIsStoredScheduledAndFitsItsWindow) {
  auto& s = start();
  const auto reply = s.book(window(go("7405", kT0, kT0 + kHourMs)), kT0);
  ASSERT_EQ(reply.status, ReplyStatus::Success) << reply.reason;
  EXPECT_GT(reply.task_id, 0);
  EXPECT_TRUE(reply.robot == "cobot1" || reply.robot == "cobot2") << reply.robot;
  EXPECT_GE(reply.planned_start, kT0);
  EXPECT_LE(reply.planned_end, kT0 + kHourMs);
  EXPECT_LT(reply.planned_start, reply.planned_end);

  const Task t = stored(reply.task_id);
  EXPECT_EQ(t.status, TaskStatus::Scheduled);
  EXPECT_EQ(t.robot, reply.robot);
  EXPECT_EQ(t.planned_start, reply.planned_start);
  EXPECT_EQ(t.planned_end, reply.planned_end);
  EXPECT_TRUE(hasEvent(reply.task_id, "booked", "mode=window"));
}

TEST_F(BookingTest, EveryTaskTypeCanBeBooked) {
  auto& s = start();
  Task object = go("7420", kT0, kT0 + kHourMs);
  object.type = TaskType::DeliverObject;
  object.start_location = "7401";
  object.object = "coffee";
  Task message = go("7410", kT0, kT0 + kHourMs);
  message.type = TaskType::DeliverMessage;
  message.message = "the seminar moved to 4pm";
  Task telepresence = go("the meeting room", kT0 + 10 * kMinuteMs, kT0 + 30 * kMinuteMs);
  telepresence.type = TaskType::Telepresence;
  Task multi;
  multi.type = TaskType::MultiObjectDeliver;
  multi.stops = {{"7401", StopAction::Pickup, "mug"},
                 {"7430", StopAction::Dropoff, "mug"},
                 {"7402", StopAction::Pickup, "book"},
                 {"7404", StopAction::Dropoff, "book"}};
  multi.window_start = kT0;
  multi.window_end = kT0 + 2 * kHourMs;
  multi.owner_name = "Alice";
  for (const Task& t : {go("7405", kT0, kT0 + kHourMs), object, message, telepresence, multi}) {
    const auto reply = s.book(window(t), kT0);
    EXPECT_EQ(reply.status, ReplyStatus::Success) << toString(t.type) << ": " << reply.reason;
    EXPECT_EQ(stored(reply.task_id).type, t.type);
  }
  // The alias was stored as the place's canonical id.
  EXPECT_EQ(store_->listTasks()[3].task.destination, "7405");
}

TEST_F(BookingTest, NowGoesFirstOnItsRobotAndThePreemptedTaskStaysThere) {
  auto& s = start();
  const auto first = s.book(window(go("7430", kT0, kT0 + kHourMs)), kT0);
  ASSERT_EQ(first.status, ReplyStatus::Success) << first.reason;
  const std::string robot = first.robot;
  s.onEvent(event(robot, first.task_id, TaskEventKind::Started, kT0 + 1000), kT0 + 1000);
  EXPECT_EQ(stored(first.task_id).status, TaskStatus::Active);

  const TimeMs now = kT0 + 5000;
  const auto urgent = s.book(onRobot(BookingMode::Now, robot, go("7402", 0, 0)), now);
  ASSERT_EQ(urgent.status, ReplyStatus::Success) << urgent.reason;
  EXPECT_EQ(urgent.robot, robot);
  EXPECT_GE(urgent.planned_start, now);

  const Task preempted = stored(first.task_id);
  EXPECT_EQ(preempted.status, TaskStatus::Scheduled);
  EXPECT_EQ(preempted.robot, robot);
  EXPECT_GE(preempted.planned_start, urgent.planned_end);
  EXPECT_TRUE(hasEvent(first.task_id, "preempted", "robot=" + robot));
  const auto order = orderOn(robot, now);
  ASSERT_EQ(order.size(), 2u);
  EXPECT_EQ(order[0], urgent.task_id);
  EXPECT_EQ(order[1], first.task_id);

  // Later re-plans keep the preempted task on its robot.
  const auto more = s.book(window(go("7404", now, now + kHourMs)), now);
  ASSERT_EQ(more.status, ReplyStatus::Success) << more.reason;
  EXPECT_EQ(stored(first.task_id).robot, robot);
  EXPECT_EQ(orderOn(robot, now).front(), urgent.task_id);
}

TEST_F(BookingTest, NowOnAnIdleRobotStartsAtOnceOnThatRobot) {
  auto& s = start();
  for (const std::string robot : {"cobot1", "cobot2"}) {
    const auto reply = s.book(onRobot(BookingMode::Now, robot, go("7405", 0, 0)), kT0);
    ASSERT_EQ(reply.status, ReplyStatus::Success) << reply.reason;
    EXPECT_EQ(reply.robot, robot);
    EXPECT_EQ(orderOn(robot, kT0).front(), reply.task_id);
    // Without a window end the booking gets the default window from now.
    EXPECT_EQ(stored(reply.task_id).window_start, kT0);
    EXPECT_EQ(stored(reply.task_id).window_end, kT0 + options_.default_window);
  }
}

TEST_F(BookingTest, ARobotCarryingAnObjectRefusesNowAndAcceptsAfterCurrent) {
  auto& s = start();
  Task delivery = go("7430", kT0, kT0 + kHourMs);
  delivery.type = TaskType::DeliverObject;
  delivery.start_location = "7401";
  delivery.object = "coffee";
  const auto booked = s.book(window(delivery), kT0);
  ASSERT_EQ(booked.status, ReplyStatus::Success) << booked.reason;
  const std::string robot = booked.robot;
  const TimeMs now = kT0 + 60 * kSecondMs;
  s.onEvent(event(robot, booked.task_id, TaskEventKind::Started, now), now);
  RobotStatus status{.robot = robot,
                     .stamp = now,
                     .pose = defaultMap().findPlace("7401")->pose,
                     .mode = RobotMode::Executing,
                     .current_task = booked.task_id,
                     .current_task_type = TaskType::DeliverObject,
                     .objects_carried = {"coffee"}};
  s.onStatus(status, now);

  const auto refused = s.book(onRobot(BookingMode::Now, robot, go("7402", 0, 0)), now);
  EXPECT_EQ(refused.status, ReplyStatus::Infeasible);
  EXPECT_NE(refused.reason.find("carrying 'coffee'"), std::string::npos) << refused.reason;
  EXPECT_EQ(stored(booked.task_id).status, TaskStatus::Active);
  EXPECT_EQ(store_->listTasks().size(), 1u);
  // The offer: when the robot is done with the delivery, as an after-current booking.
  const TimeMs current_end = stored(booked.task_id).planned_end;
  EXPECT_EQ(refused.earliest_fit, std::max(now, current_end));
  EXPECT_TRUE(refused.earliest_fit_proven);
  EXPECT_NE(refused.reason.find("book it after its current task"), std::string::npos) << refused.reason;

  const auto later = s.book(
      onRobot(BookingMode::AfterCurrent, robot, go("7402", refused.earliest_fit, refused.earliest_fit + kHourMs)), now);
  ASSERT_EQ(later.status, ReplyStatus::Success) << later.reason;
  EXPECT_EQ(later.robot, robot);
  EXPECT_GE(later.planned_start, current_end);
  EXPECT_GE(stored(later.task_id).window_start, current_end);
  const auto order = orderOn(robot, now);
  ASSERT_EQ(order.size(), 2u);
  EXPECT_EQ(order[0], booked.task_id);
  EXPECT_EQ(order[1], later.task_id);
}

TEST_F(BookingTest, NowAndAfterCurrentNameAKnownRobot) {
  auto& s = start();
  const auto reply = s.book(onRobot(BookingMode::Now, "cobot9", go("7405", 0, 0)), kT0);
  EXPECT_EQ(reply.status, ReplyStatus::Invalid);
  EXPECT_EQ(reply.field, "robot_id");
  EXPECT_TRUE(store_->listTasks().empty());
}

// --- duplicates, invalid and infeasible requests ----------------------------------------------

TEST_F(BookingTest, ADuplicateRequestIdGetsTheSameReplyAndNoSecondTask) {
  auto& s = start();
  const auto request = window(go("7405", kT0, kT0 + kHourMs), "req-1");
  const auto first = s.book(request, kT0);
  ASSERT_EQ(first.status, ReplyStatus::Success) << first.reason;
  const auto again = s.book(request, kT0 + 2000);
  EXPECT_EQ(again, first);
  EXPECT_EQ(store_->listTasks().size(), 1u);

  // Also across a restart, and also for a refusal.
  auto bad = window(go("nowhere", kT0, kT0 + kHourMs), "req-2");
  const auto refused = s.book(bad, kT0);
  EXPECT_EQ(refused.status, ReplyStatus::Invalid);
  auto& again_service = restart(kT0 + 5000);
  EXPECT_EQ(again_service.book(request, kT0 + 6000), first);
  EXPECT_EQ(again_service.book(bad, kT0 + 6000), refused);
  EXPECT_EQ(store_->listTasks().size(), 1u);
  // Another client may use the same request id.
  auto other = request;
  other.client_id = "other-client";
  const auto second = again_service.book(other, kT0 + 7000);
  ASSERT_EQ(second.status, ReplyStatus::Success) << second.reason;
  EXPECT_NE(second.task_id, first.task_id);
}

// --- batches: one commit for the bookings that arrive together -------------------------------

TEST_F(BookingTest, ABatchDecidesAsOneAtATimeWouldAndIsCommittedWhenItAnswers) {
  // Every plan change written, so that the two databases can be compared field by field.
  options_.plan_tolerance = 0;
  const std::vector<BookingRequest> requests = {
      window(go("7405", kT0, kT0 + kHourMs), "a"),
      window(go("7430", kT0, kT0 + 2 * kHourMs), "b"),
      onRobot(BookingMode::Now, "cobot1", go("7402", 0, 0)),
      window(go("Room 9999", kT0, kT0 + kHourMs), "bad"),
      window(go("7430", kT0, kT0 + 5 * kSecondMs), "short"),
      onRobot(BookingMode::AfterCurrent, "cobot2", go("7410", kT0, kT0 + 2 * kHourMs)),
      window(go("7405", kT0, kT0 + kHourMs), "a"),
      window(go("7420", kT0, kT0 + 3 * kHourMs), "c"),
  };
  auto& batched = start();
  const auto replies = batched.bookBatch(requests, kT0);

  // The same requests one at a time, on a database of their own.
  const fs::path other = path_.string() + ".one-at-a-time";
  removeDatabaseFiles(other);
  {
    auto other_store = store::TaskStore::open(other);
    BookingService single(oracle(), other_store, robots_, options_);
    single.restore(kT0);
    ASSERT_EQ(replies.size(), requests.size());
    for (std::size_t i = 0; i < requests.size(); ++i)
      EXPECT_EQ(replies[i], single.book(requests[i], kT0)) << "request " << i;
    EXPECT_EQ(store_->listTasks(), other_store.listTasks());
    for (const auto& t : other_store.listTasks()) EXPECT_EQ(store_->events(t.task.id), other_store.events(t.task.id));
    EXPECT_EQ(orderOn("cobot1", kT0), [&] {
      std::vector<TaskId> ids;
      for (const auto& sc : single.takeChangedSchedules(kT0))
        if (sc.robot == "cobot1")
          for (const auto& t : sc.tasks) ids.push_back(t.id);
      return ids;
    }());
  }
  removeDatabaseFiles(other);

  EXPECT_EQ(replies[0].status, ReplyStatus::Success) << replies[0].reason;
  EXPECT_EQ(replies[2].status, ReplyStatus::Success) << replies[2].reason;
  EXPECT_EQ(replies[3].status, ReplyStatus::Invalid);
  EXPECT_EQ(replies[4].status, ReplyStatus::Infeasible);
  EXPECT_EQ(replies[6], replies[0]);
  // What was answered is committed: another connection to the file sees every accepted task
  // and every remembered reply.
  auto reader = store::TaskStore::open(path_);
  std::size_t accepted = 0;
  for (std::size_t i = 0; i < replies.size(); ++i) {
    if (replies[i].status == ReplyStatus::Success) {
      ++accepted;
      const auto t = reader.getTask(replies[i].task_id);
      ASSERT_TRUE(t) << "request " << i;
      EXPECT_EQ(t->task.robot, replies[i].robot);
    }
    if (!requests[i].request_id.empty()) {
      EXPECT_TRUE(reader.findReply("test-client", "book:" + requests[i].request_id)) << "request " << i;
    }
  }
  EXPECT_EQ(reader.listTasks().size(), accepted - 1);  // "a" twice is one task
}

TEST_F(BookingTest, AFailedCommitAcknowledgesNothingOfItAndKeepsNothing) {
  auto& s = start();
  failCommitsOfTasksTo(path_, "7430");
  const auto a = window(go("7405", kT0, kT0 + kHourMs), "a");
  const auto b = window(go("7430", kT0, kT0 + kHourMs), "b");
  const auto c = window(go("7410", kT0, kT0 + kHourMs), "c");

  // The batch cannot commit; each request is tried on its own, and only b's own commit fails.
  const auto replies = s.bookBatch({a, b, c, a}, kT0);
  ASSERT_EQ(replies.size(), 4u);
  EXPECT_EQ(replies[0].status, ReplyStatus::Success) << replies[0].reason;
  EXPECT_EQ(replies[1].status, ReplyStatus::Error);
  EXPECT_NE(replies[1].reason.find("FOREIGN KEY"), std::string::npos) << replies[1].reason;
  EXPECT_EQ(replies[1].task_id, 0);
  EXPECT_EQ(replies[2].status, ReplyStatus::Success) << replies[2].reason;
  EXPECT_EQ(replies[3], replies[0]);
  const std::set<TaskId> kept{replies[0].task_id, replies[2].task_id};
  std::set<TaskId> stored_ids;
  for (const auto& t : store_->listTasks()) stored_ids.insert(t.task.id);
  EXPECT_EQ(stored_ids, kept);
  EXPECT_FALSE(store_->findReply("test-client", "book:b")) << "an error is not remembered";
  // Nor is anything of b in the plan the robots get.
  std::set<TaskId> planned;
  for (const auto& robot : {"cobot1", "cobot2"})
    for (TaskId id : orderOn(robot, kT0)) planned.insert(id);
  EXPECT_EQ(planned, kept);

  // A batch of one that fails leaves nothing either, and the service carries on.
  const auto lone = s.book(window(go("7430", kT0, kT0 + 2 * kHourMs), "d"), kT0);
  EXPECT_EQ(lone.status, ReplyStatus::Error);
  EXPECT_EQ(store_->listTasks().size(), 2u);
  EXPECT_EQ(s.book(window(go("7404", kT0, kT0 + kHourMs), "e"), kT0).status, ReplyStatus::Success);

  // Once the database takes it, b's repeat is a fresh try and is booked.
  execOn(path_, "DROP TRIGGER refuse_place;");
  const auto retried = s.book(b, kT0 + 1000);
  ASSERT_EQ(retried.status, ReplyStatus::Success) << retried.reason;
  EXPECT_FALSE(kept.count(retried.task_id));
  EXPECT_EQ(stored(retried.task_id).destination, "7430");
  EXPECT_EQ(s.book(b, kT0 + 2000), retried);
}

TEST_F(BookingTest, ARepeatedRequestIdGetsTheSameReplyWithinABatchAndAcrossBatches) {
  auto& s = start();
  const auto one = window(go("7405", kT0, kT0 + kHourMs), "one");
  const auto bad = window(go("nowhere", kT0, kT0 + kHourMs), "bad");
  const auto first = s.bookBatch({one, bad, one, bad}, kT0);
  ASSERT_EQ(first.size(), 4u);
  ASSERT_EQ(first[0].status, ReplyStatus::Success) << first[0].reason;
  EXPECT_EQ(first[1].status, ReplyStatus::Invalid);
  EXPECT_EQ(first[2], first[0]);
  EXPECT_EQ(first[3], first[1]);
  EXPECT_EQ(store_->listTasks().size(), 1u);

  const auto later = s.bookBatch({bad, window(go("7410", kT0, kT0 + kHourMs), "two"), one}, kT0 + 1000);
  EXPECT_EQ(later[0], first[1]);
  EXPECT_EQ(later[1].status, ReplyStatus::Success) << later[1].reason;
  EXPECT_EQ(later[2], first[0]);
  EXPECT_EQ(store_->listTasks().size(), 2u);
}

TEST_F(BookingTest, APlanThatOnlyDriftsWithTheClockIsNotRewrittenOrResent) {
  // The plan starts at `now`: while nobody moves, every re-plan moves a waiting task a little.
  auto& s = start();
  const auto a = s.book(window(go("7405", kT0, kT0 + kHourMs)), kT0);
  ASSERT_EQ(a.status, ReplyStatus::Success) << a.reason;
  const std::string robot = a.robot;
  const std::string other = robot == "cobot1" ? "cobot2" : "cobot1";
  s.takeChangedSchedules(kT0);

  const TimeMs soon = kT0 + options_.plan_tolerance / 2;
  ASSERT_EQ(s.book(onRobot(BookingMode::AfterCurrent, other, go("7410", soon, soon + kHourMs)), soon).status,
            ReplyStatus::Success);
  auto changed = s.takeChangedSchedules(soon);
  ASSERT_EQ(changed.size(), 1u);
  EXPECT_EQ(changed[0].robot, other);
  EXPECT_EQ(stored(a.task_id).planned_start, a.planned_start);

  const TimeMs later = kT0 + 2 * options_.plan_tolerance;
  ASSERT_EQ(s.book(onRobot(BookingMode::AfterCurrent, other, go("7412", later, later + kHourMs)), later).status,
            ReplyStatus::Success);
  changed = s.takeChangedSchedules(later);
  ASSERT_EQ(changed.size(), 2u);
  for (const auto& sc : changed)
    if (sc.robot == robot) {
      ASSERT_EQ(sc.tasks.size(), 1u);
      EXPECT_EQ(sc.tasks[0].planned_start, a.planned_start + 2 * options_.plan_tolerance);
    }
  EXPECT_EQ(stored(a.task_id).planned_start, a.planned_start + 2 * options_.plan_tolerance);
}

TEST_F(BookingTest, InvalidRequestsNameTheField) {
  auto& s = start();
  const auto unknown = s.book(window(go("Room 9999", kT0, kT0 + kHourMs)), kT0);
  EXPECT_EQ(unknown.status, ReplyStatus::Invalid);
  EXPECT_EQ(unknown.field, "destination");
  const auto backwards = s.book(window(go("7405", kT0 + kHourMs, kT0)), kT0);
  EXPECT_EQ(backwards.status, ReplyStatus::Invalid);
  EXPECT_FALSE(backwards.field.empty());
  EXPECT_TRUE(store_->listTasks().empty());
}

TEST_F(BookingTest, AWindowTooShortToReachIsInfeasibleWithTheEarliestFit) {
  auto& s = start();
  // Nobody is near 7430: 20 s of service in a 30 s window starting now cannot work.
  const TimeMs length = 30 * kSecondMs;
  const auto reply = s.book(window(go("7430", kT0, kT0 + length)), kT0);
  EXPECT_EQ(reply.status, ReplyStatus::Infeasible);
  EXPECT_FALSE(reply.reason.empty());
  EXPECT_NE(reply.reason.find("this task"), std::string::npos) << reply.reason;
  EXPECT_EQ(reply.reason.find("task -1"), std::string::npos) << "the trial id leaked: " << reply.reason;
  EXPECT_GT(reply.earliest_fit, kT0);
  EXPECT_TRUE(store_->listTasks().empty());
  // Shorter than the service itself: no start would ever fit.
  const auto hopeless = s.book(window(go("7430", kT0, kT0 + 5 * kSecondMs)), kT0);
  EXPECT_EQ(hopeless.status, ReplyStatus::Infeasible);
  EXPECT_FALSE(hopeless.reason.empty());

  // The earliest fit it names does fit (same window length).
  const auto retry = s.book(window(go("7430", reply.earliest_fit, reply.earliest_fit + length)), kT0);
  EXPECT_EQ(retry.status, ReplyStatus::Success) << retry.reason;
}

// Both robots hold 7405 for [T, T+20 s] (windows of 30 s) and exactly [T+30 s, T+50 s]: a 20 s
// booking there in [T, T+30 s] fits neither before nor right after the first (it would run into
// the second); the first start that fits is T+50 s, on either robot.
TEST_F(BookingTest, AnOfferDoesNotRunIntoTheNextTaskAndBooksWhenTaken) {
  auto& s = start();
  const TimeMs t = kT0 + 10 * kMinuteMs;
  for (const std::string robot : {"cobot1", "cobot2"}) {
    for (const TimeMs from : {t, t + 30 * kSecondMs}) {
      const TimeMs length = from == t ? 30 * kSecondMs : 20 * kSecondMs;
      const auto held = s.book(onRobot(BookingMode::AfterCurrent, robot, go("7405", from, from + length)), kT0);
      ASSERT_EQ(held.status, ReplyStatus::Success) << held.reason;
      ASSERT_EQ(held.planned_start, from);
    }
  }
  const TimeMs length = 30 * kSecondMs;
  const auto refused = s.book(window(go("7405", t, t + length)), kT0);
  ASSERT_EQ(refused.status, ReplyStatus::Infeasible);
  EXPECT_EQ(refused.earliest_fit, t + 50 * kSecondMs) << refused.reason;
  EXPECT_TRUE(refused.earliest_fit_proven);
  EXPECT_TRUE(refused.no_fit_reason.empty());
  EXPECT_NE(refused.reason.find("the earliest start that fits is " + formatIso8601(t + 50 * kSecondMs)),
            std::string::npos)
      << refused.reason;
  const auto taken = s.book(window(go("7405", refused.earliest_fit, refused.earliest_fit + length)), kT0);
  ASSERT_EQ(taken.status, ReplyStatus::Success) << taken.reason;
  EXPECT_EQ(taken.planned_start, refused.earliest_fit);

  // On a chosen robot (after its current task): the offer is on that robot, T+50 s too (the
  // booking just taken moves to the other robot if it was on this one).
  const auto on_robot = s.book(onRobot(BookingMode::AfterCurrent, "cobot1", go("7405", t, t + length)), kT0);
  ASSERT_EQ(on_robot.status, ReplyStatus::Infeasible);
  EXPECT_EQ(on_robot.earliest_fit, t + 50 * kSecondMs) << on_robot.reason;
  EXPECT_TRUE(on_robot.earliest_fit_proven);
  const auto taken_on_robot = s.book(
      onRobot(BookingMode::AfterCurrent, "cobot1", go("7405", on_robot.earliest_fit, on_robot.earliest_fit + length)),
      kT0);
  ASSERT_EQ(taken_on_robot.status, ReplyStatus::Success) << taken_on_robot.reason;
  EXPECT_EQ(taken_on_robot.robot, "cobot1");
  EXPECT_EQ(taken_on_robot.planned_start, on_robot.earliest_fit);
}

TEST_F(BookingTest, ARefusedNowBookingOffersWhenItsRobotCouldStartIt) {
  auto& s = start();
  // 7430 cannot be reached from the elevator in 30 s: not now, but once cobot1 gets there.
  const auto refused = s.book(onRobot(BookingMode::Now, "cobot1", go("7430", 0, kT0 + 30 * kSecondMs)), kT0);
  ASSERT_EQ(refused.status, ReplyStatus::Infeasible);
  ASSERT_GT(refused.earliest_fit, kT0) << refused.reason;
  EXPECT_TRUE(refused.earliest_fit_proven);
  EXPECT_NE(refused.reason.find("cobot1 could start it from " + formatIso8601(refused.earliest_fit)), std::string::npos)
      << refused.reason;
  const auto taken = s.book(onRobot(BookingMode::AfterCurrent, "cobot1",
                                    go("7430", refused.earliest_fit, refused.earliest_fit + 30 * kSecondMs)),
                            kT0);
  ASSERT_EQ(taken.status, ReplyStatus::Success) << taken.reason;
  EXPECT_EQ(taken.robot, "cobot1");
}

TEST_F(BookingTest, ConflictingWindowsNameTheTasksInTheWay) {
  auto& s = start({robotAt("cobot1", "elevator")});
  const TimeMs end = kT0 + 3 * kMinuteMs;
  const auto first = s.book(window(go("7430", kT0, end)), kT0);
  ASSERT_EQ(first.status, ReplyStatus::Success) << first.reason;
  const auto second = s.book(window(go("7401", kT0, end)), kT0);
  ASSERT_EQ(second.status, ReplyStatus::Infeasible);
  EXPECT_NE(second.reason.find(std::to_string(first.task_id)), std::string::npos) << second.reason;
  EXPECT_EQ(store_->listTasks().size(), 1u);
  EXPECT_EQ(stored(first.task_id).planned_start, first.planned_start);
}

// --- cancel ----------------------------------------------------------------------------------

// Who may cancel is the authorizer's (server/accounts) to decide; the core finds the task,
// asks, and does or refuses what it is told.
CancelAuthorizer allow(std::string by, std::vector<Task>* asked = nullptr) {
  return [by, asked](const Task& task) {
    if (asked) asked->push_back(task);
    return CancelVerdict{true, by, "", ""};
  };
}
CancelAuthorizer refuse(std::string by, std::string reason, std::string field = {}) {
  return [=](const Task&) { return CancelVerdict{false, by, reason, field}; };
}

TEST_F(BookingTest, AnAllowedCancelIsDoneAndTheOwnerNotified) {
  auto& s = start();
  const auto booked = s.book(window(go("7405", kT0, kT0 + kHourMs, "Alice")), kT0);
  ASSERT_EQ(booked.status, ReplyStatus::Success);
  std::vector<Task> asked;
  const auto reply = s.cancel({.task_id = booked.task_id}, kT0 + 1000, allow("root (administrator)", &asked));
  EXPECT_EQ(reply.status, ReplyStatus::Success) << reply.reason;
  EXPECT_EQ(reply.owner_name, "Alice");
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].id, booked.task_id);
  EXPECT_EQ(asked[0].owner_name, "Alice");
  EXPECT_EQ(stored(booked.task_id).status, TaskStatus::Cancelled);
  EXPECT_TRUE(hasEvent(booked.task_id, "cancelled", "by root (administrator)"));
  const auto outbox = notices();
  ASSERT_EQ(outbox.size(), 1u);
  EXPECT_EQ(outbox[0].to_address, "alice@example.org");
  EXPECT_NE(outbox[0].subject.find("#" + std::to_string(booked.task_id) + " was cancelled"), std::string::npos)
      << outbox[0].subject;
  EXPECT_NE(outbox[0].body.find("root (administrator)"), std::string::npos) << outbox[0].body;
  EXPECT_TRUE(orderOn(booked.robot, kT0 + 1000).empty());

  // A second cancel of a finished task changes nothing, and nobody is asked.
  const auto twice = s.cancel({.task_id = booked.task_id}, kT0 + 2000, allow("Alice", &asked));
  EXPECT_EQ(twice.status, ReplyStatus::Invalid);
  EXPECT_EQ(asked.size(), 1u);
  EXPECT_EQ(notices().size(), 1u);
}

TEST_F(BookingTest, ARefusedCancelChangesNothingAndIsLogged) {
  auto& s = start();
  const auto booked = s.book(window(go("7405", kT0, kT0 + kHourMs, "Alice")), kT0);
  const Task before = stored(booked.task_id);
  const auto reply = s.cancel({.task_id = booked.task_id}, kT0 + 1000, refuse("Mallory", "not hers"));
  EXPECT_EQ(reply.status, ReplyStatus::Unauthorized);
  EXPECT_EQ(reply.reason, "not hers");
  EXPECT_EQ(reply.owner_name, "Alice");
  const auto pin = s.cancel({.task_id = booked.task_id}, kT0 + 1000, refuse("a passer-by", "a PIN is needed", "pin"));
  EXPECT_EQ(pin.status, ReplyStatus::Unauthorized);
  EXPECT_EQ(pin.field, "pin");
  EXPECT_EQ(stored(booked.task_id), before);
  EXPECT_TRUE(hasEvent(booked.task_id, "cancel-refused", "asked by Mallory"));
  EXPECT_TRUE(hasEvent(booked.task_id, "cancel-refused", "asked by a passer-by"));
  EXPECT_TRUE(notices().empty());
  EXPECT_EQ(orderOn(booked.robot, kT0 + 1000), std::vector<TaskId>{booked.task_id});
}

TEST_F(BookingTest, CancelTheCurrentTaskOfARobot) {
  auto& s = start();
  const auto booked = s.book(window(go("7405", kT0, kT0 + kHourMs)), kT0);
  EXPECT_EQ(s.cancel({.robot = booked.robot}, kT0, allow("Alice")).status, ReplyStatus::NotFound);
  s.onEvent(event(booked.robot, booked.task_id, TaskEventKind::Started, kT0 + 1000), kT0 + 1000);
  const auto reply = s.cancel({.robot = booked.robot}, kT0 + 2000, allow("Alice"));
  EXPECT_EQ(reply.status, ReplyStatus::Success) << reply.reason;
  EXPECT_EQ(reply.task_id, booked.task_id);
  EXPECT_EQ(stored(booked.task_id).status, TaskStatus::Cancelled);
}

// --- robot events and lost robots --------------------------------------------------------------

TEST_F(BookingTest, EventsMoveTheStatusAndReplan) {
  auto& s = start({robotAt("cobot1", "elevator")});
  const auto a = s.book(window(go("7405", kT0, kT0 + kHourMs)), kT0);
  const auto b = s.book(window(go("7430", kT0, kT0 + kHourMs)), kT0);
  const auto c = s.book(window(go("7402", kT0, kT0 + kHourMs)), kT0);
  ASSERT_EQ(orderOn("cobot1", kT0).size(), 3u);

  TimeMs now = kT0 + 10 * kSecondMs;
  s.onEvent(event("cobot1", a.task_id, TaskEventKind::Started, now), now);
  EXPECT_EQ(stored(a.task_id).status, TaskStatus::Active);
  EXPECT_EQ(store_->getTask(a.task_id)->actual_start, now);

  now += 30 * kSecondMs;
  s.onEvent(event("cobot1", a.task_id, TaskEventKind::Completed, now), now);
  EXPECT_EQ(stored(a.task_id).status, TaskStatus::Completed);
  EXPECT_EQ(store_->getTask(a.task_id)->actual_end, now);
  auto order = orderOn("cobot1", now);
  EXPECT_EQ(std::count(order.begin(), order.end(), a.task_id), 0);
  EXPECT_EQ(order.size(), 2u);
  for (TaskId id : order) EXPECT_GE(stored(id).planned_start, now);  // re-planned from now

  s.onEvent(event("cobot1", b.task_id, TaskEventKind::Started, now), now);
  s.onEvent(event("cobot1", b.task_id, TaskEventKind::Preempted, now + 1000), now + 1000);
  EXPECT_EQ(stored(b.task_id).status, TaskStatus::Scheduled);
  EXPECT_TRUE(hasEvent(b.task_id, "preempted", "pin=robot robot=cobot1"));

  now += 5 * kSecondMs;
  s.onEvent(event("cobot1", c.task_id, TaskEventKind::Started, now), now);
  s.onEvent(event("cobot1", c.task_id, TaskEventKind::Failed, now), now);
  EXPECT_EQ(stored(c.task_id).status, TaskStatus::Failed);
  EXPECT_TRUE(hasEvent(c.task_id, "failed"));
  EXPECT_EQ(notices().size(), 1u);
  EXPECT_EQ(orderOn("cobot1", now), std::vector<TaskId>{b.task_id});

  // A late or repeated event changes a finished task no more.
  s.onEvent(event("cobot1", a.task_id, TaskEventKind::Started, now), now);
  EXPECT_EQ(stored(a.task_id).status, TaskStatus::Completed);
}

TEST_F(BookingTest, AStatusNamingATaskMarksItActive) {
  auto& s = start();
  const auto a = s.book(window(go("7405", kT0, kT0 + kHourMs)), kT0);
  RobotStatus status{.robot = a.robot,
                     .stamp = kT0 + 1000,
                     .pose = robotAt(a.robot, a.robot == "cobot1" ? "elevator" : "lobby").pose,
                     .mode = RobotMode::Executing,
                     .current_task = a.task_id};
  s.onStatus(status, kT0 + 1000);
  EXPECT_EQ(stored(a.task_id).status, TaskStatus::Active);
}

TEST_F(BookingTest, ALostRobotsPendingTasksMoveToTheOther) {
  auto& s = start();
  // Both report (a configured robot never heard from is given up after the grace period too).
  s.onStatus(RobotStatus{.robot = "cobot1", .stamp = kT0, .pose = robotAt("cobot1", "elevator").pose}, kT0);
  s.onStatus(RobotStatus{.robot = "cobot2", .stamp = kT0, .pose = robotAt("cobot2", "lobby").pose}, kT0);
  std::vector<TaskId> on_cobot1;
  for (const auto& place : {"7402", "7404", "7406", "7430", "7401", "7403"}) {
    const auto r = s.book(window(go(place, kT0, kT0 + 2 * kHourMs)), kT0);
    ASSERT_EQ(r.status, ReplyStatus::Success) << r.reason;
    if (r.robot == "cobot1") on_cobot1.push_back(r.task_id);
  }
  ASSERT_FALSE(on_cobot1.empty());
  s.onRobotLost("cobot1", kT0 + 1000);
  s.tick(kT0 + 1000 + ServiceOptions{}.robot_lost_grace - 1);
  EXPECT_TRUE(s.robots().at("cobot1").alive) << "given up before its grace period ended";
  for (TaskId id : on_cobot1) EXPECT_EQ(stored(id).robot, "cobot1") << id;
  s.tick(kT0 + 1000 + ServiceOptions{}.robot_lost_grace);
  EXPECT_FALSE(s.robots().at("cobot1").alive);
  for (TaskId id : on_cobot1) {
    EXPECT_EQ(stored(id).robot, "cobot2") << id;
    EXPECT_EQ(stored(id).status, TaskStatus::Scheduled);
  }
  EXPECT_TRUE(orderOn("cobot1", kT0 + 1000).empty());
  EXPECT_EQ(orderOn("cobot2", kT0 + 1000).size(), 6u);
  EXPECT_TRUE(notices().empty());
  // A booking for the lost robot itself is refused.
  EXPECT_EQ(s.book(onRobot(BookingMode::Now, "cobot1", go("7405", 0, 0)), kT0 + 2000).status, ReplyStatus::Infeasible);
}

TEST_F(BookingTest, ALostRobotsTasksFailWithANoticeWhenNobodyCanTakeThem) {
  auto& s = start({robotAt("cobot1", "elevator")});
  const auto a = s.book(window(go("7405", kT0, kT0 + kHourMs)), kT0);
  const auto b = s.book(window(go("7430", kT0, kT0 + kHourMs)), kT0);
  s.onRobotLost("cobot1", kT0 + 1000);
  s.tick(kT0 + 1000 + ServiceOptions{}.robot_lost_grace);
  EXPECT_EQ(stored(a.task_id).status, TaskStatus::Failed);
  EXPECT_EQ(stored(b.task_id).status, TaskStatus::Failed);
  EXPECT_EQ(notices().size(), 2u);
  EXPECT_TRUE(store_->openTasks().empty());
}

TEST_F(BookingTest, ARobotBackWithinItsGracePeriodKeepsItsTasks) {
  auto& s = start();
  std::vector<TaskId> on_cobot1;
  for (const auto& place : {"7402", "7404", "7406", "7430"}) {
    const auto r = s.book(window(go(place, kT0, kT0 + 2 * kHourMs)), kT0);
    if (r.robot == "cobot1") on_cobot1.push_back(r.task_id);
  }
  ASSERT_FALSE(on_cobot1.empty());
  s.onRobotLost("cobot1", kT0 + 1000);
  RobotStatus back{.robot = "cobot1", .stamp = kT0 + 5000, .pose = robotAt("cobot1", "elevator").pose};
  s.onStatus(back, kT0 + 5000);
  s.tick(kT0 + 1000 + 2 * ServiceOptions{}.robot_lost_grace);
  EXPECT_TRUE(s.robots().at("cobot1").alive);
  for (TaskId id : on_cobot1) EXPECT_EQ(stored(id).robot, "cobot1") << id;
}

// --- restore and publishing ---------------------------------------------------------------------

TEST_F(BookingTest, RestoreRebuildsOpenTasksAndPins) {
  auto& s = start();
  const auto a = s.book(window(go("7405", kT0, kT0 + 2 * kHourMs)), kT0);
  const auto urgent = s.book(onRobot(BookingMode::Now, "cobot2", go("7430", 0, 0)), kT0);
  const auto later = s.book(onRobot(BookingMode::AfterCurrent, "cobot1", go("7402", kT0, kT0 + 2 * kHourMs)), kT0);
  const auto gone = s.book(window(go("7404", kT0, kT0 + 2 * kHourMs)), kT0);
  ASSERT_EQ(s.cancel({.task_id = gone.task_id}, kT0, allow("Alice")).status, ReplyStatus::Success);
  const auto before = s.takeChangedSchedules(kT0);
  std::int64_t highest = 0;
  for (const auto& sc : before) highest = std::max(highest, sc.revision);

  auto& again = restart(kT0 + 10 * kSecondMs);
  const auto open = store_->openTasks();
  ASSERT_EQ(open.size(), 3u);
  EXPECT_EQ(stored(gone.task_id).status, TaskStatus::Cancelled);

  const auto after = again.takeChangedSchedules(kT0 + 10 * kSecondMs);
  ASSERT_EQ(after.size(), 2u) << "every robot's schedule is published once after a restart";
  std::set<TaskId> planned;
  for (const auto& sc : after) {
    EXPECT_GT(sc.revision, highest) << sc.robot;
    for (const auto& t : sc.tasks) planned.insert(t.id);
  }
  EXPECT_EQ(planned, (std::set<TaskId>{a.task_id, urgent.task_id, later.task_id}));
  for (const auto& sc : after)
    if (sc.robot == "cobot2") {
      ASSERT_FALSE(sc.tasks.empty());
      EXPECT_EQ(sc.tasks.front().id, urgent.task_id);  // still first
    }
  EXPECT_EQ(stored(later.task_id).robot, "cobot1");  // still pinned
  EXPECT_TRUE(again.takeChangedSchedules(kT0 + 11 * kSecondMs).empty());
  // The pins are the store's columns, which the restart read back.
  const auto pinned = store_->getTask(later.task_id);
  EXPECT_EQ(pinned->pin, "robot");
  EXPECT_EQ(pinned->pin_robot, "cobot1");
  EXPECT_EQ(store_->getTask(urgent.task_id)->pin_robot, "cobot2");
  EXPECT_EQ(store_->getTask(a.task_id)->pin, "");
}

TEST_F(BookingTest, OnlyChangedSchedulesArePublishedWithRisingRevisions) {
  auto& s = start();
  auto first = s.takeChangedSchedules(kT0);
  ASSERT_EQ(first.size(), 2u);
  std::map<std::string, std::int64_t> revision;
  for (const auto& sc : first) {
    EXPECT_TRUE(sc.tasks.empty());
    revision[sc.robot] = sc.revision;
  }
  EXPECT_TRUE(s.takeChangedSchedules(kT0).empty());

  const auto reply = s.book(onRobot(BookingMode::Now, "cobot1", go("7405", 0, 0)), kT0 + 1000);
  ASSERT_EQ(reply.status, ReplyStatus::Success);
  const auto changed = s.takeChangedSchedules(kT0 + 1000);
  ASSERT_EQ(changed.size(), 1u);
  EXPECT_EQ(changed[0].robot, "cobot1");
  EXPECT_GT(changed[0].revision, revision["cobot1"]);
  EXPECT_EQ(changed[0].computed_at, kT0 + 1000);
  ASSERT_EQ(changed[0].tasks.size(), 1u);
  EXPECT_EQ(changed[0].tasks[0].id, reply.task_id);
  EXPECT_EQ(changed[0].tasks[0].planned_start, reply.planned_start);
  EXPECT_TRUE(s.takeChangedSchedules(kT0 + 1000).empty());
}

TEST_F(BookingTest, ImprovementKeepsEverySchedulePlausible) {
  auto& s = start();
  for (const auto& place : {"7402", "7430", "7404", "7401", "7406"})
    ASSERT_EQ(s.book(window(go(place, kT0, kT0 + kHourMs)), kT0).status, ReplyStatus::Success);
  s.improve(kT0 + 1000);
  EXPECT_FALSE(s.wantsImprovement());
  for (const auto& t : store_->openTasks()) {
    EXPECT_GE(t.task.planned_start, t.task.window_start);
    EXPECT_LE(t.task.planned_end, t.task.window_end);
  }
}

// --- Planner -----------------------------------------------------------------------------------

// --- what the server is told: checked, not trusted ------------------------------------------

TEST_F(BookingTest, ARequestIdReusedWithDifferentContentIsRefusedAndBooksNothing) {
  auto& s = start();
  const auto first = s.book(window(go("7405", kT0, kT0 + kHourMs), "req-1"), kT0);
  ASSERT_EQ(first.status, ReplyStatus::Success) << first.reason;
  // The client's resend: the same reply.
  EXPECT_EQ(s.book(window(go("7405", kT0, kT0 + kHourMs), "req-1"), kT0 + 1000), first);
  // Other content under the same id: refused, naming why, and nothing booked or changed.
  for (const Task& other : {go("7430", kT0, kT0 + kHourMs), go("7405", kT0, kT0 + 2 * kHourMs),
                            go("7405", kT0, kT0 + kHourMs, "Mallory")}) {
    const auto again = s.book(window(other, "req-1"), kT0 + 2000);
    EXPECT_EQ(again.status, ReplyStatus::Invalid);
    EXPECT_EQ(again.reason, "request id reused with different content");
    EXPECT_EQ(again.field, "request_id");
    EXPECT_EQ(again.task_id, 0);
  }
  EXPECT_EQ(store_->listTasks().size(), 1u);
  // The first reply is still what a resend gets, also after a restart.
  EXPECT_EQ(restart(kT0 + 3000).book(window(go("7405", kT0, kT0 + kHourMs), "req-1"), kT0 + 3000), first);

  // Cancels too.
  CancelRequest cancel{
      .client_id = "test-client", .request_id = "c-1", .task_id = first.task_id, .requester = "Mallory"};
  const auto refused = service_->cancel(cancel, kT0 + 4000, refuse("Mallory", "not hers"));
  EXPECT_EQ(refused.status, ReplyStatus::Unauthorized);
  EXPECT_EQ(service_->cancel(cancel, kT0 + 5000, refuse("Mallory", "not hers")), refused);
  cancel.requester = "Alice";
  const auto reused = service_->cancel(cancel, kT0 + 6000, allow("Alice"));
  EXPECT_EQ(reused.status, ReplyStatus::Invalid);
  EXPECT_EQ(reused.reason, "request id reused with different content");
  EXPECT_EQ(stored(first.task_id).status, TaskStatus::Scheduled);
}

TEST_F(BookingTest, WindowTimesOutOfTheSaneRangeAreRefusedBeforeAnyArithmetic) {
  auto& s = start();
  constexpr TimeMs kMax = std::numeric_limits<TimeMs>::max(), kMin = std::numeric_limits<TimeMs>::min();
  const std::vector<std::pair<Task, std::string>> cases{
      {go("7405", kT0, kMax), "end_time"},              // far in the future: end - start overflowed
      {go("7405", kMin, kT0 + kHourMs), "start_time"},  // far in the past
      {go("7405", -kHourMs, kT0 + kHourMs), "start_time"},
      {go("7405", kT0, kLatestTime), "end_time"},  // 2200 is out
      {go("7405", kEarliestTime - 1, kT0 + kHourMs), "start_time"},
  };
  for (const auto& [task, field] : cases) {
    const auto r = s.book(window(task), kT0);
    EXPECT_EQ(r.status, ReplyStatus::Invalid) << field;
    EXPECT_EQ(r.field, field);
    EXPECT_NE(r.reason.find("out of range"), std::string::npos) << r.reason;
  }
  // NEW_TASK_NOW and NEW_TASK_LATER compute their windows: 0 is "not given", extremes are refused.
  EXPECT_EQ(s.book(onRobot(BookingMode::Now, "cobot1", go("7405", 0, kMax)), kT0).field, "end_time");
  EXPECT_EQ(s.book(onRobot(BookingMode::AfterCurrent, "cobot1", go("7405", kMax, 0)), kT0).field, "start_time");
  EXPECT_EQ(s.book(onRobot(BookingMode::Now, "cobot1", go("7405", 0, 0)), kT0).status, ReplyStatus::Success);
  EXPECT_EQ(store_->listTasks().size(), 1u);
}

TEST_F(BookingTest, AnOwnerNameTheJsonWriterWouldRejectIsRefusedAtBooking) {
  auto& s = start();
  for (const std::string bad : {"Ann \xC0\xAF", "Ann \xE0\x80\xAF", "Ann \xF0\x80\x80\xAF",  // overlong
                                "Ann \xED\xA0\x80", "Ann \xED\xBF\xBF",                      // surrogates
                                "Ann \xF4\x90\x80\x80", "Ann \xF5\x80\x80\x80",              // above U+10FFFF
                                "Ann \xE2\x82", "Ann \x80"}) {                               // truncated, stray
    const auto r = s.book(window(go("7405", kT0, kT0 + kHourMs, bad)), kT0);
    EXPECT_EQ(r.status, ReplyStatus::Invalid) << ::testing::PrintToString(bad);
    EXPECT_EQ(r.field, "owner_name");
    EXPECT_EQ(r.reason.rfind("not valid UTF-8 at byte 4", 0), 0u) << r.reason;
  }
  const auto good =
      s.book(window(go("7405", kT0, kT0 + kHourMs, "Zo\xC3\xAB \xE5\xB1\xB1\xE7\x94\xB0 \xF0\x9F\xA4\x96")), kT0);
  EXPECT_EQ(good.status, ReplyStatus::Success) << good.reason;
  EXPECT_EQ(store_->listTasks().size(), 1u);
}

TEST_F(BookingTest, AConfiguredRobotNeverHeardFromIsGivenUpAfterTheGracePeriod) {
  auto& s = start();  // restored at kT0
  s.onStatus(RobotStatus{.robot = "cobot1", .stamp = kT0, .pose = robotAt("cobot1", "elevator").pose}, kT0);
  const TimeMs grace = options_.robot_lost_grace;
  s.tick(kT0 + grace - 1);
  EXPECT_TRUE(s.robots().at("cobot2").alive);
  s.tick(kT0 + grace);
  EXPECT_FALSE(s.robots().at("cobot2").alive) << "cobot2 never reported and is still planned on";
  EXPECT_TRUE(s.robots().at("cobot1").alive);
  for (const auto& place : {"7402", "7404", "7430"}) {
    const auto r = s.book(window(go(place, kT0 + grace, kT0 + 2 * kHourMs)), kT0 + grace);
    ASSERT_EQ(r.status, ReplyStatus::Success) << r.reason;
    EXPECT_EQ(r.robot, "cobot1");
  }
  // Its first status brings it in.
  s.onStatus(RobotStatus{.robot = "cobot2", .stamp = kT0 + grace + 1, .pose = robotAt("cobot2", "lobby").pose},
             kT0 + grace + 1);
  EXPECT_TRUE(s.robots().at("cobot2").alive);
}

TEST_F(BookingTest, AnEventFromARobotTheTaskIsNotAssignedToIsRefused) {
  auto& s = start({robotAt("cobot1", "elevator")});
  const auto a = s.book(window(go("7405", kT0, kT0 + kHourMs)), kT0);
  ASSERT_EQ(a.robot, "cobot1");
  const TimeMs now = kT0 + kSecondMs;
  for (const std::string forger : {"mallory", "cobot2", ""})
    for (auto kind :
         {TaskEventKind::Completed, TaskEventKind::Cancelled, TaskEventKind::Started, TaskEventKind::Failed})
      s.onEvent(event(forger, a.task_id, kind, now), now);
  EXPECT_EQ(stored(a.task_id).status, TaskStatus::Scheduled);
  EXPECT_EQ(s.refusedEvents(), 12u);
  EXPECT_TRUE(notices().empty());
  // A status naming another robot's task does not start it either.
  s.onStatus(RobotStatus{.robot = "mallory", .stamp = now, .mode = RobotMode::Executing, .current_task = a.task_id},
             now);
  EXPECT_EQ(stored(a.task_id).status, TaskStatus::Scheduled);
  // Its own robot's events count.
  s.onEvent(event("cobot1", a.task_id, TaskEventKind::Started, now), now);
  EXPECT_EQ(stored(a.task_id).status, TaskStatus::Active);
}

TEST_F(BookingTest, EventsHeardAgainAfterARestartChangeNothing) {
  auto& s = start({robotAt("cobot1", "elevator")});
  const auto a = s.book(window(go("7405", kT0, kT0 + kHourMs)), kT0);
  const auto b = s.book(window(go("7430", kT0, kT0 + 2 * kHourMs)), kT0);
  ASSERT_EQ(a.robot, "cobot1");
  ASSERT_EQ(b.robot, "cobot1");
  // What cobot1's event writer keeps: a was started, preempted, started again and completed;
  // b started last.
  auto progress = event("cobot1", a.task_id, TaskEventKind::ActionProgress, kT0 + 3000);
  progress.action = "navigate";
  progress.detail = "arrived";
  const std::vector<TaskEvent> history{
      event("cobot1", a.task_id, TaskEventKind::Started, kT0 + 1000),
      event("cobot1", a.task_id, TaskEventKind::Preempted, kT0 + 2000),
      event("cobot1", a.task_id, TaskEventKind::Started, kT0 + 2500),
      progress,
      event("cobot1", a.task_id, TaskEventKind::Completed, kT0 + 4000),
      event("cobot1", b.task_id, TaskEventKind::Started, kT0 + 5000),
  };
  for (const auto& e : history) s.onEvent(e, e.stamp);
  ASSERT_EQ(stored(a.task_id).status, TaskStatus::Completed);
  ASSERT_EQ(stored(b.task_id).status, TaskStatus::Active);
  const auto log_a = store_->events(a.task_id), log_b = store_->events(b.task_id);

  // A (re)started server hears all of it again, and twice more for good measure.
  auto& again = restart(kT0 + 10'000);
  for (int round = 0; round < 3; ++round)
    for (const auto& e : history) again.onEvent(e, kT0 + 10'000);
  EXPECT_EQ(stored(a.task_id).status, TaskStatus::Completed);
  EXPECT_EQ(stored(b.task_id).status, TaskStatus::Active);
  EXPECT_EQ(store_->events(a.task_id), log_a);
  EXPECT_EQ(store_->events(b.task_id), log_b);
  // A preemption of a task that is not running is no news either.
  auto& s2 = *service_;
  const auto c = s2.book(window(go("7402", kT0 + 10'000, kT0 + 3 * kHourMs)), kT0 + 10'000);
  ASSERT_EQ(c.status, ReplyStatus::Success) << c.reason;
  s2.onEvent(event("cobot1", c.task_id, TaskEventKind::Preempted, kT0 + 11'000), kT0 + 11'000);
  EXPECT_FALSE(hasEvent(c.task_id, "preempted"));
}

// Found by the fuzzer: a second NEW_TASK_NOW booking on a robot before it started the first gave
// the solver two first tasks for it, and the booking an internal error.
TEST_F(BookingTest, TwoNowBookingsInARowBothGoFirstInTurn) {
  auto& s = start();
  const auto first = s.book(onRobot(BookingMode::Now, "cobot1", go("7405", 0, 0)), kT0);
  ASSERT_EQ(first.status, ReplyStatus::Success) << first.reason;
  const auto second = s.book(onRobot(BookingMode::Now, "cobot1", go("7430", 0, 0)), kT0 + 100);
  ASSERT_EQ(second.status, ReplyStatus::Success) << second.reason;
  EXPECT_EQ(second.robot, "cobot1");
  EXPECT_EQ(orderOn("cobot1", kT0 + 100), (std::vector<TaskId>{second.task_id, first.task_id}));
  // And a robot that reports starting another task while a NOW booking waits.
  const auto later = s.book(window(go("7402", kT0, kT0 + 2 * kHourMs)), kT0 + 200);
  ASSERT_EQ(later.status, ReplyStatus::Success);
  if (later.robot == "cobot1") {
    s.onEvent(event("cobot1", later.task_id, TaskEventKind::Started, kT0 + 300), kT0 + 300);
    const auto third = s.book(window(go("7404", kT0, kT0 + 2 * kHourMs)), kT0 + 400);
    EXPECT_NE(third.status, ReplyStatus::Error) << third.reason;
  }
}

// Found by the fuzzer: a task whose window had passed (nothing re-planned since) made every new
// booking infeasible, with that task's reason.
TEST_F(BookingTest, AStaleTaskInThePlanDoesNotRefuseANewBooking) {
  auto& s = start();
  const auto old = s.book(window(go("7405", kT0, kT0 + 10 * kMinuteMs)), kT0);
  ASSERT_EQ(old.status, ReplyStatus::Success);
  const TimeMs later = kT0 + kHourMs;  // its window is long gone
  const auto fresh = s.book(window(go("7430", later, later + kHourMs)), later);
  EXPECT_EQ(fresh.status, ReplyStatus::Success) << fresh.reason;
  EXPECT_EQ(stored(old.task_id).status, TaskStatus::Failed);  // the re-plan failed it, with a notice
  EXPECT_EQ(notices().size(), 1u);
}

TEST_F(BookingTest, ATaskQueryAnswersWithTheNewestTasksUpToItsLimit) {
  options_.max_query_tasks = 2;
  auto& s = start();
  std::vector<TaskId> ids;
  for (const auto& place : {"7402", "7404", "7430"})
    ids.push_back(s.book(window(go(place, kT0, kT0 + 2 * kHourMs)), kT0).task_id);
  const auto reply = s.query({.kind = QueryKind::Tasks}, kT0);
  ASSERT_EQ(reply.tasks.size(), 2u);
  EXPECT_EQ(reply.tasks[0].id, ids[1]);
  EXPECT_EQ(reply.tasks[1].id, ids[2]);
  EXPECT_EQ(reply.reason, "the newest 2 of 3 tasks");
}

TEST(Planner, BuildsBlocksPinsAndLeavesOutDeadRobotsAndUnknownPlaces) {
  Planner planner(oracle(), {});
  std::vector<RobotState> robots = {robotAt("cobot1", "elevator"), robotAt("cobot2", "lobby"),
                                    robotAt("cobot3", "7401")};
  robots[2].alive = false;
  Task a = go("7405", kT0, kT0 + kHourMs);
  a.id = 1;
  Task b = go("7430", kT0, kT0 + kHourMs);
  b.id = 2;
  Task c = go("Room 9999", kT0, kT0 + kHourMs);
  c.id = 3;
  Task d = go("7402", kT0, kT0 + kHourMs);
  d.id = 4;
  d.status = TaskStatus::Active;
  d.robot = "cobot1";
  const auto built = planner.build(kT0, robots, {{a, Pin::None, ""}, {b, Pin::RobotFirst, "cobot2"}, {c}, {d}});
  const auto& p = built.problem;
  ASSERT_EQ(p.robots.size(), 2u);
  EXPECT_EQ(p.robots[0].id, "cobot1");
  EXPECT_EQ(p.robots[1].id, "cobot2");
  EXPECT_EQ(p.travel.ms.size(), defaultMap().places().size() + 2);
  ASSERT_EQ(built.unplannable.size(), 1u);
  EXPECT_NE(built.unplannable.at(3).find("Room 9999"), std::string::npos);
  ASSERT_EQ(p.tasks.size(), 3u);
  EXPECT_EQ(p.tasks[0].robot, std::nullopt);
  EXPECT_FALSE(p.tasks[0].first);
  EXPECT_EQ(p.tasks[0].entry, *defaultMap().indexOf("7405"));
  EXPECT_EQ(p.tasks[0].duration, scheduling::ServiceTimes{}.ask);
  EXPECT_EQ(p.tasks[1].robot, "cobot2");
  EXPECT_TRUE(p.tasks[1].first);
  EXPECT_EQ(p.tasks[2].robot, "cobot1");  // active: stays first on its robot
  EXPECT_TRUE(p.tasks[2].first);
}

TEST(Planner, ARobotPassingADoorJambCanStillBePlanned) {
  // cobot1 turns through the door of the westmost south office, 0.2 m from its jamb: closer to
  // the wall than the travel oracle's clearance. Its row of travel times must not be empty, or
  // its active task would be infeasible and every booking that re-solves would be refused.
  Planner planner(oracle(), {});
  RobotState robot{.id = "cobot1", .pose = {0.65, 5.0, 1.57}};
  ASSERT_FALSE(oracle().isFree(robot.pose.position()));
  Task active = go("7405", kT0, kT0 + kHourMs);
  active.id = 1;
  active.status = TaskStatus::Active;
  active.robot = "cobot1";
  const auto built = planner.build(kT0, {robot}, {{active}});
  const auto& p = built.problem;
  ASSERT_EQ(p.robots.size(), 1u);
  const auto& row = p.travel.ms[p.robots[0].location];
  EXPECT_NE(row[*defaultMap().indexOf("7405")], scheduling::kNoPath);
  EXPECT_TRUE(std::none_of(row.begin(), row.end(), [](TimeMs t) { return t == scheduling::kNoPath; }));
}

TEST(Planner, AppliesASolutionAndListsEachRobotsTasksInOrder) {
  Task a = go("7405", kT0, kT0 + kHourMs);
  a.id = 1;
  Task b = go("7430", kT0, kT0 + kHourMs);
  b.id = 2;
  Task untouched = go("7402", kT0, kT0 + kHourMs);
  untouched.id = 3;
  scheduling::Schedule schedule;
  schedule.robots = {{"cobot1", {{2, kT0 + 100, kT0 + 200}, {1, kT0 + 300, kT0 + 400}}}, {"cobot2", {}}};
  const auto planned = Planner::apply(schedule, {a, b, untouched});
  EXPECT_EQ(planned[0].robot, "cobot1");
  EXPECT_EQ(planned[0].planned_start, kT0 + 300);
  EXPECT_EQ(planned[0].planned_end, kT0 + 400);
  EXPECT_EQ(planned[0].status, TaskStatus::Scheduled);
  EXPECT_EQ(planned[2], untouched);
  const auto per_robot = Planner::perRobot(schedule, planned);
  ASSERT_EQ(per_robot.at("cobot1").size(), 2u);
  EXPECT_EQ(per_robot.at("cobot1")[0].id, 2);
  EXPECT_EQ(per_robot.at("cobot1")[1].id, 1);
  EXPECT_TRUE(per_robot.at("cobot2").empty());
}

}  // namespace
}  // namespace cobot::server
