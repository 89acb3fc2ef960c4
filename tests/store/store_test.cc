#include "server/store/account_store.h"
#include "server/store/task_store.h"
#include "server/store/users_file.h"

#include "common/config.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <sys/wait.h>
#include <unistd.h>
#include <csignal>
#include <cstdio>
#include <fstream>

namespace cobot::store {
namespace {

namespace fs = std::filesystem;

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cobot_store_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path db() const { return dir_ / "tasks.db"; }

  fs::path dir_;
};

Task everyField() {
  Task t;
  t.type = TaskType::MultiObjectDeliver;
  t.start_location = "7401";
  t.destination = "7405";
  t.window_start = 1'800'000'000'000;
  t.window_end = 1'800'000'900'000;
  t.object = "coffee";
  t.owner_name = "Zoë Müller";
  t.owner_email = "zoe@example.org";
  t.message = "Meeting moved to 3pm.\nBring slides.";
  t.stops = {{"7401", StopAction::Pickup, "mail"}, {"7410", StopAction::Dropoff, "mail"}};
  t.priority = 7;
  t.status = TaskStatus::Scheduled;
  t.robot = "cobot2";
  t.planned_start = 1'800'000'100'000;
  t.planned_end = 1'800'000'400'000;
  return t;
}

TEST_F(StoreTest, CreatesTheSchemaAndReopensAtTheSameVersion) {
  {
    auto store = TaskStore::open(db());
    EXPECT_EQ(store.schemaVersion(), TaskStore::kSchemaVersion);
    store.insertTask(everyField(), 5);
  }
  auto again = TaskStore::open(db());
  EXPECT_EQ(again.schemaVersion(), TaskStore::kSchemaVersion);
  EXPECT_EQ(again.listTasks().size(), 1u);
}

TEST_F(StoreTest, VersionThreeTakesEachTasksPinFromItsLatestPinEvent) {
  TaskId pinned = 0, first = 0, unpinned = 0, free = 0;
  {
    auto store = TaskStore::open(db());
    pinned = store.insertTask(everyField(), 5);
    first = store.insertTask(everyField(), 5);
    unpinned = store.insertTask(everyField(), 5);
    free = store.insertTask(everyField(), 5);
    store.appendEvent(pinned, 6, "booked", "", "pin=robot robot=cobot1 mode=after_current by=Ann");
    store.appendEvent(first, 6, "booked", "", "pin=first robot=cobot2 mode=now by=Bo");
    store.appendEvent(unpinned, 6, "booked", "", "pin=robot robot=cobot2 mode=now by=Cy");
    store.appendEvent(unpinned, 7, "unpinned", "cobot2", "pin=none robot cobot2 lost");
    store.appendEvent(free, 6, "booked", "", "pin=none mode=window by=Di");
    store.appendEvent(pinned, 8, "progress", "cobot1", "pin=first robot=cobot9");  // not a pin event
  }
  // The file as version 2 left it: no pin columns.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db().c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw,
                         "ALTER TABLE tasks DROP COLUMN pin; ALTER TABLE tasks DROP COLUMN pin_robot; "
                         "UPDATE schema_version SET version = 2",
                         nullptr, nullptr, nullptr),
            SQLITE_OK)
      << sqlite3_errmsg(raw);
  sqlite3_close(raw);

  auto store = TaskStore::open(db());
  EXPECT_EQ(store.schemaVersion(), 3);
  EXPECT_EQ(store.getTask(pinned)->pin, "robot");
  EXPECT_EQ(store.getTask(pinned)->pin_robot, "cobot1");
  EXPECT_EQ(store.getTask(first)->pin, "first");
  EXPECT_EQ(store.getTask(first)->pin_robot, "cobot2");
  EXPECT_EQ(store.getTask(unpinned)->pin, "");
  EXPECT_EQ(store.getTask(unpinned)->pin_robot, "");
  EXPECT_EQ(store.getTask(free)->pin, "");
  EXPECT_TRUE(store.setPin(free, "robot", "cobot3", 9));
  EXPECT_EQ(store.getTask(free)->pin_robot, "cobot3");
  EXPECT_FALSE(store.setPin(999, "robot", "cobot3", 9));
}

TEST_F(StoreTest, RefusesADatabaseFromANewerProgram) {
  TaskStore::open(db());
  // A newer program migrated the file further.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db().c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "UPDATE schema_version SET version = 99", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  try {
    TaskStore::open(db());
    FAIL() << "opened a schema from the future";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 99"), std::string::npos) << e.what();
  }
}

TEST_F(StoreTest, TaskRoundTripsEveryField) {
  auto store = TaskStore::open(db());
  const Task task = everyField();
  const TaskId id = store.insertTask(task, 1000);
  ASSERT_GT(id, 0);

  auto got = store.getTask(id);
  ASSERT_TRUE(got);
  Task expected = task;
  expected.id = id;
  EXPECT_EQ(got->task, expected);
  EXPECT_EQ(got->created, 1000);
  EXPECT_EQ(got->updated, 1000);
  EXPECT_FALSE(got->actual_start);
  EXPECT_FALSE(got->actual_end);

  StoredTask changed = *got;
  changed.task.status = TaskStatus::Completed;
  changed.task.robot = "cobot3";
  changed.task.stops.pop_back();
  changed.task.priority = 2;
  changed.actual_start = 1'800'000'150'000;
  changed.actual_end = 1'800'000'390'000;
  changed.created = 0;  // ignored: created is kept
  ASSERT_TRUE(store.updateTask(changed, 2000));

  got = store.getTask(id);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->task, changed.task);
  EXPECT_EQ(got->actual_start, changed.actual_start);
  EXPECT_EQ(got->actual_end, changed.actual_end);
  EXPECT_EQ(got->created, 1000);
  EXPECT_EQ(got->updated, 2000);

  EXPECT_FALSE(store.getTask(id + 100));
  StoredTask missing = changed;
  missing.task.id = id + 100;
  EXPECT_FALSE(store.updateTask(missing, 3000));
}

TEST_F(StoreTest, UpdatePlanWritesOnlyThePlan) {
  auto store = TaskStore::open(db());
  const TaskId id = store.insertTask(everyField(), 1000);
  StoredTask with_actual = *store.getTask(id);
  with_actual.actual_start = 1'800'000'150'000;
  ASSERT_TRUE(store.updateTask(with_actual, 1500));

  Task plan = with_actual.task;
  plan.status = TaskStatus::Active;
  plan.robot = "cobot1";
  plan.planned_start = 1'800'000'200'000;
  plan.planned_end = 1'800'000'500'000;
  plan.destination = "7499";  // not part of the plan: kept as booked
  plan.owner_name = "Mallory";
  ASSERT_TRUE(store.updatePlan(plan, 2000));

  const auto got = store.getTask(id);
  ASSERT_TRUE(got);
  Task expected = with_actual.task;
  expected.status = TaskStatus::Active;
  expected.robot = "cobot1";
  expected.planned_start = plan.planned_start;
  expected.planned_end = plan.planned_end;
  EXPECT_EQ(got->task, expected);
  EXPECT_EQ(got->actual_start, with_actual.actual_start);
  EXPECT_EQ(got->created, 1000);
  EXPECT_EQ(got->updated, 2000);

  plan.id = id + 100;
  EXPECT_FALSE(store.updatePlan(plan, 3000));
}

TEST_F(StoreTest, EveryTypeAndStatusRoundTrips) {
  auto store = TaskStore::open(db());
  for (const TaskType type : kAllTaskTypes)
    for (const TaskStatus status : {TaskStatus::Pending, TaskStatus::Scheduled, TaskStatus::Active,
                                    TaskStatus::Completed, TaskStatus::Cancelled, TaskStatus::Failed}) {
      Task t = everyField();
      t.type = type;
      t.status = status;
      const TaskId id = store.insertTask(t, 0);
      const auto got = store.getTask(id);
      ASSERT_TRUE(got);
      EXPECT_EQ(got->task.type, type);
      EXPECT_EQ(got->task.status, status);
    }
}

TEST_F(StoreTest, ListsByRobotAndStatusAndOpenTasks) {
  auto store = TaskStore::open(db());
  const auto add = [&](const std::string& robot, TaskStatus status) {
    Task t = everyField();
    t.robot = robot;
    t.status = status;
    return store.insertTask(t, 0);
  };
  const TaskId a = add("cobot1", TaskStatus::Pending);
  const TaskId b = add("cobot1", TaskStatus::Completed);
  const TaskId c = add("cobot2", TaskStatus::Active);
  const TaskId d = add("", TaskStatus::Pending);
  const TaskId e = add("cobot2", TaskStatus::Cancelled);

  const auto ids = [](const std::vector<StoredTask>& tasks) {
    std::vector<TaskId> out;
    for (const auto& t : tasks) out.push_back(t.task.id);
    return out;
  };
  EXPECT_EQ(ids(store.listTasks()), (std::vector<TaskId>{a, b, c, d, e}));
  EXPECT_EQ(ids(store.listTasks({.robot = "cobot1", .statuses = {}})), (std::vector<TaskId>{a, b}));
  EXPECT_EQ(ids(store.listTasks({.robot = "", .statuses = {}})), (std::vector<TaskId>{d}));
  EXPECT_EQ(ids(store.listTasks({.robot = std::nullopt, .statuses = {TaskStatus::Pending, TaskStatus::Cancelled}})),
            (std::vector<TaskId>{a, d, e}));
  EXPECT_EQ(ids(store.listTasks({.robot = "cobot2", .statuses = {TaskStatus::Active}})), (std::vector<TaskId>{c}));
  EXPECT_EQ(ids(store.openTasks()), (std::vector<TaskId>{a, c, d}));
}

TEST_F(StoreTest, EventsComeBackInTheOrderAppended) {
  auto store = TaskStore::open(db());
  const TaskId one = store.insertTask(everyField(), 0);
  const TaskId two = store.insertTask(everyField(), 0);
  store.appendEvent(one, 50, "booked", "", "by Zoë");
  store.appendEvent(two, 10, "booked", "", "");
  store.appendEvent(one, 40, "scheduled", "cobot1", "start 12:00");  // earlier time, later entry
  store.appendEvent(one, 40, "started", "cobot1", "");

  const auto log = store.events(one);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0].kind, "booked");
  EXPECT_EQ(log[0].detail, "by Zoë");
  EXPECT_EQ(log[0].time, 50);
  EXPECT_EQ(log[1].kind, "scheduled");
  EXPECT_EQ(log[1].robot, "cobot1");
  EXPECT_EQ(log[2].kind, "started");
  EXPECT_LT(log[0].seq, log[1].seq);
  EXPECT_LT(log[1].seq, log[2].seq);
  for (const auto& entry : log) EXPECT_EQ(entry.task, one);
  EXPECT_EQ(store.events(two).size(), 1u);
  EXPECT_TRUE(store.events(two + 1).empty());
}

TEST_F(StoreTest, EventForAnUnknownTaskIsRefused) {
  auto store = TaskStore::open(db());
  EXPECT_THROW(store.appendEvent(42, 0, "booked", "", ""), StoreError);
}

TEST_F(StoreTest, UsersAreFoundIgnoringCaseAndKeepTheirRole) {
  auto store = TaskStore::open(db());
  store.upsertUser({"Alice", "alice@example.org", UserRole::Administrator});
  store.upsertUser({"bob", "bob@example.org", UserRole::User});

  auto alice = store.findUser("ALICE");
  ASSERT_TRUE(alice);
  EXPECT_EQ(*alice, (User{"Alice", "alice@example.org", UserRole::Administrator}));
  EXPECT_EQ(store.findUser("Bob")->role, UserRole::User);
  EXPECT_FALSE(store.findUser("carol"));

  // Same name in another case: one user, updated.
  store.upsertUser({"aLiCe", "alice@cs.example.org", UserRole::User});
  const auto users = store.listUsers();
  ASSERT_EQ(users.size(), 2u);
  EXPECT_EQ(users[0], (User{"aLiCe", "alice@cs.example.org", UserRole::User}));
  EXPECT_EQ(users[1].name, "bob");
}

TEST_F(StoreTest, OutboxRetriesWithExponentialBackoffUntilDelivered) {
  auto store = TaskStore::open(db());
  const Backoff backoff{.initial = 1000, .factor = 2.0, .max = 5000};
  EXPECT_EQ(backoff.delayAfter(1), 1000);
  EXPECT_EQ(backoff.delayAfter(2), 2000);
  EXPECT_EQ(backoff.delayAfter(3), 4000);
  EXPECT_EQ(backoff.delayAfter(4), 5000);
  EXPECT_EQ(backoff.delayAfter(60), 5000);

  const auto first = store.enqueueNotice({"Zoë", "zoe@example.org", "Task 1 cancelled", "body 1"}, 100);
  const auto second = store.enqueueNotice({"Bob", "bob@example.org", "Task 2 failed", "body 2"}, 200);
  EXPECT_TRUE(store.dueNotices(99).empty());
  ASSERT_EQ(store.dueNotices(150).size(), 1u);
  auto due = store.dueNotices(200);
  ASSERT_EQ(due.size(), 2u);
  EXPECT_EQ(due[0].id, first);
  EXPECT_EQ(due[0].to_name, "Zoë");
  EXPECT_EQ(due[0].subject, "Task 1 cancelled");
  EXPECT_EQ(due[0].body, "body 1");
  EXPECT_EQ(due[0].created, 100);
  EXPECT_EQ(due[0].attempts, 0);
  EXPECT_EQ(store.dueNotices(200, 1).size(), 1u);

  store.markFailed(first, 300, "connection refused", backoff);
  auto notice = store.getNotice(first);
  ASSERT_TRUE(notice);
  EXPECT_EQ(notice->attempts, 1);
  EXPECT_EQ(notice->last_error, "connection refused");
  EXPECT_EQ(notice->next_attempt, 1300);
  EXPECT_FALSE(notice->delivered);
  EXPECT_EQ(store.dueNotices(1299).size(), 1u);  // only the second
  EXPECT_EQ(store.dueNotices(1299)[0].id, second);

  store.markFailed(first, 1300, "timeout", backoff);
  EXPECT_EQ(store.getNotice(first)->next_attempt, 3300);
  EXPECT_EQ(store.getNotice(first)->attempts, 2);

  store.markDelivered(second, 400);
  EXPECT_EQ(store.getNotice(second)->delivered, 400);
  EXPECT_EQ(store.undeliveredCount(), 1u);
  ASSERT_EQ(store.dueNotices(3300).size(), 1u);
  store.markDelivered(first, 3300);
  EXPECT_TRUE(store.dueNotices(1'000'000).empty());
  EXPECT_EQ(store.undeliveredCount(), 0u);
  EXPECT_EQ(store.getNotice(first)->attempts, 2);
}

TEST_F(StoreTest, DuplicateRequestFindsTheSameReply) {
  auto store = TaskStore::open(db());
  const std::string reply("SUCCESS\0task=7", 14);  // replies are opaque bytes
  TaskId id = 0;
  store.transaction([&] {
    id = store.insertTask(everyField(), 10);
    store.rememberReply("cobotctl-1", "req-1", reply, 10);
  });
  EXPECT_EQ(store.findReply("cobotctl-1", "req-1"), reply);
  EXPECT_FALSE(store.findReply("cobotctl-1", "req-2"));
  EXPECT_FALSE(store.findReply("cobotctl-2", "req-1"));
  EXPECT_TRUE(store.getTask(id));

  store.rememberReply("web", "r", "late", 500);
  EXPECT_EQ(store.forgetRepliesBefore(100), 1u);
  EXPECT_FALSE(store.findReply("cobotctl-1", "req-1"));
  EXPECT_EQ(store.findReply("web", "r"), "late");
}

TEST_F(StoreTest, ATransactionThatThrowsLeavesNothing) {
  auto store = TaskStore::open(db());
  EXPECT_THROW(store.transaction([&] {
    store.insertTask(everyField(), 10);
    store.rememberReply("c", "r", "reply", 10);
    throw std::runtime_error("scheduler broke");
  }),
               std::runtime_error);
  EXPECT_TRUE(store.listTasks().empty());
  EXPECT_FALSE(store.findReply("c", "r"));

  // An inner transaction that fails undoes only its own writes.
  store.transaction([&] {
    store.insertTask(everyField(), 10);
    try {
      store.transaction([&] {
        store.rememberReply("c", "r", "reply", 10);
        throw std::runtime_error("inner");
      });
    } catch (const std::runtime_error&) {}
  });
  EXPECT_EQ(store.listTasks().size(), 1u);
  EXPECT_FALSE(store.findReply("c", "r"));
}

TEST_F(StoreTest, ACommittedBookingSurvivesKillNine) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipe_fds[0]);
    auto store = TaskStore::open(db());
    TaskId id = 0;
    store.transaction([&] {
      id = store.insertTask(everyField(), 77);
      store.rememberReply("client", "request", "reply", 77);
    });
    // Acknowledge the booking, then wait to be killed: no destructor, no close, no checkpoint.
    if (::write(pipe_fds[1], &id, sizeof id) != sizeof id) ::_exit(2);
    for (;;) ::pause();
  }
  ::close(pipe_fds[1]);
  TaskId id = 0;
  const auto got_bytes = ::read(pipe_fds[0], &id, sizeof id);
  ::close(pipe_fds[0]);
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_EQ(got_bytes, static_cast<ssize_t>(sizeof id));
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);

  auto store = TaskStore::open(db());
  const auto task = store.getTask(id);
  ASSERT_TRUE(task);
  EXPECT_EQ(task->task.owner_name, "Zoë Müller");
  EXPECT_EQ(task->created, 77);
  EXPECT_EQ(store.findReply("client", "request"), "reply");
}

TEST_F(StoreTest, AFileThatIsNotADatabaseGivesAClearError) {
  {
    std::ofstream junk(db());
    junk << std::string(8192, 'x');
  }
  try {
    TaskStore::open(db());
    FAIL() << "opened a file of junk";
  } catch (const StoreError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(db().string()), std::string::npos) << what;
    EXPECT_NE(what.find("not a database"), std::string::npos) << what;
  }
}

TEST_F(StoreTest, AnUnwritablePathGivesAClearError) {
  const fs::path nowhere = dir_ / "no" / "such" / "folder" / "tasks.db";
  try {
    TaskStore::open(nowhere);
    FAIL() << "opened " << nowhere;
  } catch (const StoreError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(nowhere.string()), std::string::npos) << what;
    EXPECT_NE(what.find("unable to open"), std::string::npos) << what;
  }
  // A folder where the file should be.
  EXPECT_THROW(TaskStore::open(dir_), StoreError);
}

// The store keeps hashes, it does not make them (server/accounts does): a stand-in.
std::string fakeHash(std::string_view password) { return "$argon2id$fake$" + std::string(password); }

TEST_F(StoreTest, SeedsUsersFromAFile) {
  const fs::path file = dir_ / "users.yaml";
  std::ofstream(file) << "users:\n"
                         "  - name: Alice\n    email: alice@example.org\n    role: administrator\n"
                         "  - name: Zoë Müller\n    email: zoe@example.org\n";
  auto store = TaskStore::open(db());
  EXPECT_EQ(seedUsers(store, file, fakeHash), 2u);
  EXPECT_EQ(store.findUser("alice")->role, UserRole::Administrator);
  EXPECT_EQ(store.findUser("Zoë Müller")->role, UserRole::User);
  EXPECT_EQ(store.findUser("Zoë Müller")->email, "zoe@example.org");
}

TEST_F(StoreTest, UsersFileErrorsNameTheProblem) {
  const auto rejected = [&](const std::string& yaml, const std::string& expected) {
    const fs::path file = dir_ / "bad.yaml";
    std::ofstream(file) << yaml;
    try {
      loadUsers(file);
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  rejected("users:\n  - email: a@b.org\n", "name");
  rejected("users:\n  - name: A\n    email: nobody\n", "not an email");
  rejected("users:\n  - name: A\n    email: a@b.org\n    role: boss\n", "boss");
  rejected("users:\n  - name: A\n    email: a@b.org\n  - name: a\n    email: c@d.org\n", "twice");
  rejected("users:\n  - name: A\n    email: a@b.org\n    phone: 1\n", "phone");
  rejected("users:\n  - name: A\n    email: a@b.org\n    password_file: missing.pw\n", "cannot read the password file");
  rejected("users:\n  - name: A\n    email: a@b.org\n    password_hash: secret\n", "not an argon2id hash");
  std::ofstream(dir_ / "a.pw") << "pw-of-a\n";
  rejected("users:\n  - name: A\n    email: a@b.org\n    password_file: a.pw\n    password_hash: \"$argon2id$x\"\n",
           "not both");
}

TEST_F(StoreTest, TheUsersFileSeedsPasswordsOnlyForAccountsThatHaveNone) {
  fs::create_directories(dir_ / "secrets");
  std::ofstream(dir_ / "secrets" / "alice.pw") << "alice-first\r\nignored second line\n";
  const fs::path file = dir_ / "users.yaml";
  std::ofstream(file) << "users:\n"
                         "  - name: Alice\n    email: alice@example.org\n    password_file: secrets/alice.pw\n"
                         "  - name: Bob\n    email: bob@example.org\n    password_hash: \"$argon2id$given\"\n"
                         "  - name: Carol\n    email: carol@example.org\n";
  auto store = TaskStore::open(db());
  AccountStore accounts(store);
  seedUsers(store, file, fakeHash);
  EXPECT_EQ(accounts.find("alice")->password_hash, "$argon2id$fake$alice-first");  // relative to the users file
  EXPECT_EQ(accounts.find("Bob")->password_hash, "$argon2id$given");
  EXPECT_EQ(accounts.find("Carol")->password_hash, "");  // cannot sign in
  // A password changed since survives the next start; email and role are the file's again.
  accounts.setPasswordHash("Alice", "$argon2id$changed");
  store.upsertUser({"Alice", "old@example.org", UserRole::Administrator});
  seedUsers(store, file, fakeHash);
  EXPECT_EQ(accounts.find("Alice")->password_hash, "$argon2id$changed");
  EXPECT_EQ(accounts.find("Alice")->user, (User{"Alice", "alice@example.org", UserRole::User}));
}

TEST_F(StoreTest, SessionsAreFoundByTheirSelectorAndRevoked) {
  auto store = TaskStore::open(db());
  AccountStore accounts(store);
  store.upsertUser({"Alice", "alice@example.org", UserRole::User});
  const std::string hash("\x01\x00\xff", 3);  // raw bytes, NULs too
  accounts.addSession({"s1", hash, "Alice", 100, 1000, std::nullopt, "cli-1"});
  accounts.addSession({"s2", hash, "alice", 100, 1000, std::nullopt, "cli-2"});
  accounts.addSession({"s3", hash, "Alice", 100, 200, std::nullopt, "cli-3"});
  EXPECT_EQ(accounts.session("s1"), (Session{"s1", hash, "Alice", 100, 1000, std::nullopt, "cli-1"}));
  EXPECT_FALSE(accounts.session("s9"));
  EXPECT_EQ(accounts.revoke("s1", 300), 1u);
  EXPECT_EQ(accounts.revoke("s1", 301), 0u);  // once
  EXPECT_EQ(accounts.session("s1")->revoked, TimeMs{300});
  // All of a user's live sessions but one; an expired one (s3) is left as it is.
  EXPECT_EQ(accounts.revokeAll("ALICE", 400, "none"), 1u);
  EXPECT_EQ(accounts.session("s2")->revoked, TimeMs{400});
  EXPECT_FALSE(accounts.session("s3")->revoked);
  EXPECT_TRUE(accounts.remove("alice"));
  EXPECT_FALSE(accounts.session("s2"));
  EXPECT_FALSE(accounts.find("Alice"));
  EXPECT_FALSE(accounts.remove("alice"));
}

TEST_F(StoreTest, AttemptsAndTheAuditLogSurviveReopening) {
  {
    auto store = TaskStore::open(db());
    AccountStore accounts(store);
    accounts.setAttempts("login:alice", {3, 1500});
    accounts.appendAudit({.time = 1000,
                          .kind = "login-failed",
                          .who = "alice",
                          .identity = "cli-1",
                          .robot = "",
                          .detail = "wrong password"});
    accounts.appendAudit(
        {.time = 2000, .kind = "cancel", .who = "bob", .identity = "cli-2", .robot = "cobot1", .detail = "task 3"});
    accounts.appendAudit(
        {.time = 3000, .kind = "login-failed", .who = "alice", .identity = "cli-1", .robot = "", .detail = "again"});
  }
  auto store = TaskStore::open(db());
  AccountStore accounts(store);
  EXPECT_EQ(store.schemaVersion(), TaskStore::kSchemaVersion);
  EXPECT_EQ(accounts.attempts("login:alice"), (Attempts{3, 1500}));
  accounts.clearAttempts("login:alice");
  EXPECT_EQ(accounts.attempts("login:alice"), Attempts{});
  const auto since = accounts.auditSince(2000, 10);
  ASSERT_EQ(since.size(), 2u);
  EXPECT_EQ(since[0].kind, "cancel");
  EXPECT_EQ(since[0].robot, "cobot1");
  EXPECT_LT(since[0].seq, since[1].seq);
  EXPECT_EQ(accounts.auditSince(0, 1).size(), 1u);
  EXPECT_EQ(accounts.auditTimes("login-failed", 0, 10), (std::vector<TimeMs>{3000, 1000}));
}

}  // namespace
}  // namespace cobot::store
