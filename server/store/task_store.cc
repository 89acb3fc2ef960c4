#include "server/store/task_store.h"

#include "common/text.h"
#include "server/store/sqlite_db.h"

#include <sqlite3.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <unordered_map>

namespace cobot::store {
namespace {

// Migration i takes the schema from version i to i + 1. Never edit a released entry; append.
constexpr const char* kMigrations[] = {
    R"sql(
CREATE TABLE tasks (
  id             INTEGER PRIMARY KEY AUTOINCREMENT,  -- AUTOINCREMENT: an id is never reused
  type           TEXT    NOT NULL,
  start_location TEXT    NOT NULL,
  destination    TEXT    NOT NULL,
  window_start   INTEGER NOT NULL,
  window_end     INTEGER NOT NULL,
  object         TEXT    NOT NULL,
  owner_name     TEXT    NOT NULL,
  owner_email    TEXT    NOT NULL,
  message        TEXT    NOT NULL,
  stops          TEXT    NOT NULL,  -- JSON [{"place","action","object"}]
  priority       INTEGER NOT NULL,
  status         TEXT    NOT NULL,
  robot          TEXT    NOT NULL,
  planned_start  INTEGER NOT NULL,
  planned_end    INTEGER NOT NULL,
  actual_start   INTEGER,
  actual_end     INTEGER,
  created        INTEGER NOT NULL,
  updated        INTEGER NOT NULL
);
CREATE INDEX tasks_by_status ON tasks(status);
CREATE INDEX tasks_by_robot ON tasks(robot);

CREATE TABLE task_events (
  seq    INTEGER PRIMARY KEY AUTOINCREMENT,
  task   INTEGER NOT NULL REFERENCES tasks(id),
  time   INTEGER NOT NULL,
  kind   TEXT    NOT NULL,
  robot  TEXT    NOT NULL,
  detail TEXT    NOT NULL
);
CREATE INDEX task_events_by_task ON task_events(task, seq);

CREATE TABLE users (
  name  TEXT NOT NULL PRIMARY KEY COLLATE NOCASE,
  email TEXT NOT NULL,
  role  TEXT NOT NULL CHECK (role IN ('user', 'administrator'))
);

CREATE TABLE outbox (
  id           INTEGER PRIMARY KEY AUTOINCREMENT,
  to_name      TEXT    NOT NULL,
  to_address   TEXT    NOT NULL,
  subject      TEXT    NOT NULL,
  body         TEXT    NOT NULL,
  created      INTEGER NOT NULL,
  attempts     INTEGER NOT NULL DEFAULT 0,
  next_attempt INTEGER NOT NULL,
  delivered    INTEGER,
  last_error   TEXT    NOT NULL DEFAULT ''
);
CREATE INDEX outbox_due ON outbox(next_attempt) WHERE delivered IS NULL;

CREATE TABLE requests (
  client  TEXT    NOT NULL,
  request TEXT    NOT NULL,
  reply   BLOB    NOT NULL,
  created INTEGER NOT NULL,
  PRIMARY KEY (client, request)
);
)sql",
    // 2: accounts (server/store/account_store.h). An empty hash is no password (no PIN): that
    // user cannot sign in (speak a PIN) until one is set.
    R"sql(
ALTER TABLE users ADD COLUMN password_hash TEXT NOT NULL DEFAULT '';  -- argon2id string
ALTER TABLE users ADD COLUMN pin_hash      TEXT NOT NULL DEFAULT '';  -- argon2id string

CREATE TABLE sessions (
  selector    TEXT    NOT NULL PRIMARY KEY,  -- the token's public half
  secret_hash BLOB    NOT NULL,              -- BLAKE2b-256 of its secret half; the token itself is never stored
  user        TEXT    NOT NULL COLLATE NOCASE,
  created     INTEGER NOT NULL,
  expires     INTEGER NOT NULL,
  revoked     INTEGER,                       -- when it was revoked (logout, password change), NULL while valid
  identity    TEXT    NOT NULL               -- who asked for it on the bus
);
CREATE INDEX sessions_by_user ON sessions(user);

CREATE TABLE throttle (
  key          TEXT    NOT NULL PRIMARY KEY,  -- "login:<name>", "pin:<name>" (lower case)
  failures     INTEGER NOT NULL,              -- in a row
  last_failure INTEGER NOT NULL
);

CREATE TABLE audit (
  seq      INTEGER PRIMARY KEY AUTOINCREMENT,
  time     INTEGER NOT NULL,
  kind     TEXT    NOT NULL,
  who      TEXT    NOT NULL,
  identity TEXT    NOT NULL,
  robot    TEXT    NOT NULL,
  detail   TEXT    NOT NULL
);
CREATE INDEX audit_by_time ON audit(time);
CREATE INDEX audit_by_kind ON audit(kind, time);
)sql",
    // 3: a task's pin (what the scheduler may not change: its robot, or its robot and first
    // place) as columns. Before, it was only in the details of the task's booked, preempted and
    // unpinned events ("pin=robot robot=cobot1 mode=now ..."): taken from the latest of those.
    R"sql(
ALTER TABLE tasks ADD COLUMN pin       TEXT NOT NULL DEFAULT '';  -- '', 'robot' or 'first'
ALTER TABLE tasks ADD COLUMN pin_robot TEXT NOT NULL DEFAULT '';
CREATE TEMP TABLE pin_details AS
  SELECT e.task AS task, e.detail AS detail FROM task_events e
  WHERE e.kind IN ('booked', 'preempted', 'unpinned')
    AND e.seq = (SELECT MAX(seq) FROM task_events l WHERE l.task = e.task AND l.kind IN ('booked', 'preempted', 'unpinned'));
UPDATE tasks SET
  pin = COALESCE((SELECT CASE WHEN detail LIKE 'pin=first robot=%' THEN 'first'
                              WHEN detail LIKE 'pin=robot robot=%' THEN 'robot' ELSE '' END
                  FROM pin_details WHERE pin_details.task = tasks.id), ''),
  pin_robot = COALESCE((SELECT CASE WHEN detail LIKE 'pin=first robot=%' OR detail LIKE 'pin=robot robot=%' THEN
                                      rtrim(substr(substr(detail, 17), 1, instr(substr(detail, 17) || ' ', ' ') - 1))
                                    ELSE '' END
                        FROM pin_details WHERE pin_details.task = tasks.id), '');
DROP TABLE pin_details;
)sql",
};
static_assert(std::size(kMigrations) == TaskStore::kSchemaVersion);

constexpr const char* kTaskColumns =
    "id, type, start_location, destination, window_start, window_end, object, owner_name, "
    "owner_email, message, stops, priority, status, robot, planned_start, planned_end, "
    "actual_start, actual_end, created, updated, pin, pin_robot";

constexpr const char* kNoticeColumns =
    "id, to_name, to_address, subject, body, created, attempts, next_attempt, delivered, last_error";

std::string stopsToJson(const std::vector<TaskStop>& stops) {
  auto array = nlohmann::json::array();
  for (const auto& stop : stops)
    array.push_back({{"place", stop.place}, {"action", std::string(toString(stop.action))}, {"object", stop.object}});
  return array.dump();
}

std::vector<TaskStop> stopsFromJson(const std::string& text) {
  std::vector<TaskStop> stops;
  for (const auto& item : nlohmann::json::parse(text)) {
    const auto action = parseStopAction(item.at("action").get<std::string>());
    if (!action) throw StoreError("unknown stop action '" + item.at("action").get<std::string>() + "'");
    stops.push_back({item.at("place").get<std::string>(), *action, item.at("object").get<std::string>()});
  }
  return stops;
}

// Binds the Task fields in kTaskColumns order from `type` to `planned_end`.
void bindTaskFields(Statement& s, const Task& t) {
  s.bind(toString(t.type))
      .bind(t.start_location)
      .bind(t.destination)
      .bind(t.window_start)
      .bind(t.window_end)
      .bind(t.object)
      .bind(t.owner_name)
      .bind(t.owner_email)
      .bind(t.message)
      .bind(stopsToJson(t.stops))
      .bind(static_cast<std::int64_t>(t.priority))
      .bind(toString(t.status))
      .bind(t.robot)
      .bind(t.planned_start)
      .bind(t.planned_end);
}

StoredTask readTask(const Database& store, const Statement& s) {
  StoredTask r;
  Task& t = r.task;
  t.id = s.integer(0);
  const auto corrupt = [&](const std::string& what) -> StoreError {
    return StoreError(store.path.string() + ": task " + std::to_string(t.id) + ": " + what);
  };
  const auto type = parseTaskType(s.text(1));
  if (!type) throw corrupt("unknown type '" + s.text(1) + "'");
  t.type = *type;
  t.start_location = s.text(2);
  t.destination = s.text(3);
  t.window_start = s.integer(4);
  t.window_end = s.integer(5);
  t.object = s.text(6);
  t.owner_name = s.text(7);
  t.owner_email = s.text(8);
  t.message = s.text(9);
  try {
    t.stops = stopsFromJson(s.text(10));
  } catch (const std::exception& e) {
    throw corrupt(std::string("bad stops: ") + e.what());
  }
  t.priority = static_cast<int>(s.integer(11));
  const auto status = parseTaskStatus(s.text(12));
  if (!status) throw corrupt("unknown status '" + s.text(12) + "'");
  t.status = *status;
  t.robot = s.text(13);
  t.planned_start = s.integer(14);
  t.planned_end = s.integer(15);
  r.actual_start = s.optionalInteger(16);
  r.actual_end = s.optionalInteger(17);
  r.created = s.integer(18);
  r.updated = s.integer(19);
  r.pin = s.text(20);
  r.pin_robot = s.text(21);
  return r;
}

Notice readNotice(const Statement& s) {
  Notice n;
  n.id = s.integer(0);
  n.to_name = s.text(1);
  n.to_address = s.text(2);
  n.subject = s.text(3);
  n.body = s.text(4);
  n.created = s.integer(5);
  n.attempts = static_cast<int>(s.integer(6));
  n.next_attempt = s.integer(7);
  n.delivered = s.optionalInteger(8);
  n.last_error = s.text(9);
  return n;
}

int readSchemaVersion(Database& store) {
  store.exec("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
  Statement s(store, "SELECT max(version) FROM schema_version");
  return s.step() ? static_cast<int>(s.optionalInteger(0).value_or(0)) : 0;
}

}  // namespace

std::string_view toString(UserRole role) { return role == UserRole::Administrator ? "administrator" : "user"; }

std::optional<UserRole> parseUserRole(std::string_view text) {
  const std::string lower = asciiLower(text);
  if (lower == "user") return UserRole::User;
  if (lower == "administrator" || lower == "admin") return UserRole::Administrator;
  return std::nullopt;
}

TimeMs Backoff::delayAfter(int failures) const {
  const double delay = static_cast<double>(initial) * std::pow(factor, std::max(failures, 1) - 1);
  return delay >= static_cast<double>(max) ? max : static_cast<TimeMs>(delay);
}

TaskStore TaskStore::open(const std::filesystem::path& path) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  const int rc = sqlite3_open_v2(path.c_str(), &impl->db,
                                 SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) impl->fail("cannot open the task database");
  sqlite3_extended_result_codes(impl->db, 1);
  sqlite3_busy_timeout(impl->db, 5000);

  // The first statement that reads the file is where a corrupt or foreign file shows up.
  {
    Statement wal(*impl, "PRAGMA journal_mode=WAL");
    if (!wal.step() || wal.text(0) != "wal") impl->fail("cannot switch the journal to WAL");
  }
  // FULL: a commit is fsynced before it returns, so an acknowledged booking survives a crash.
  impl->exec("PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;");

  int version = readSchemaVersion(*impl);
  if (version > kSchemaVersion)
    throw StoreError(path.string() + ": schema version " + std::to_string(version) + " is newer than this program's " +
                     std::to_string(kSchemaVersion));
  for (; version < kSchemaVersion; ++version) {
    impl->exec("BEGIN IMMEDIATE");
    try {
      impl->exec(kMigrations[version]);
      impl->exec("DELETE FROM schema_version");
      Statement(*impl, "INSERT INTO schema_version (version) VALUES (?)").bind(version + 1).run();
      impl->exec("COMMIT");
    } catch (...) {
      sqlite3_exec(impl->db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }
  impl->schema_version = version;
  return TaskStore(std::move(impl));
}

TaskStore::TaskStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TaskStore::TaskStore(TaskStore&&) noexcept = default;
TaskStore& TaskStore::operator=(TaskStore&&) noexcept = default;
TaskStore::~TaskStore() = default;

const std::filesystem::path& TaskStore::path() const { return impl_->path; }
int TaskStore::schemaVersion() const { return impl_->schema_version; }

void TaskStore::transaction(const std::function<void()>& body) {
  std::lock_guard lock(impl_->mutex);
  // The outermost level is a real transaction, inner levels are savepoints, so that an inner
  // body that throws undoes only its own writes if the outer body catches and carries on.
  const int depth = impl_->transaction_depth;
  const std::string savepoint = "level" + std::to_string(depth);
  impl_->exec(depth == 0 ? "BEGIN IMMEDIATE" : ("SAVEPOINT " + savepoint).c_str());
  ++impl_->transaction_depth;
  try {
    body();
  } catch (...) {
    --impl_->transaction_depth;
    const std::string undo = depth == 0 ? "ROLLBACK" : "ROLLBACK TO " + savepoint + "; RELEASE " + savepoint;
    sqlite3_exec(impl_->db, undo.c_str(), nullptr, nullptr, nullptr);
    throw;
  }
  --impl_->transaction_depth;
  if (depth > 0) {
    impl_->exec(("RELEASE " + savepoint).c_str());
    return;
  }
  if (sqlite3_exec(impl_->db, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(impl_->db);
    sqlite3_exec(impl_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw StoreError(impl_->path.string() + ": commit failed: " + message);
  }
}

TaskId TaskStore::insertTask(const Task& task, TimeMs now, const std::string& pin, const std::string& pin_robot) {
  std::lock_guard lock(impl_->mutex);
  Statement s(*impl_,
              "INSERT INTO tasks (type, start_location, destination, window_start, window_end, "
              "object, owner_name, owner_email, message, stops, priority, status, robot, "
              "planned_start, planned_end, actual_start, actual_end, created, updated, pin, pin_robot) "
              "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, NULL, NULL, ?, ?, ?, ?)");
  bindTaskFields(s, task);
  s.bind(now).bind(now).bind(pin).bind(pin_robot).run();
  return sqlite3_last_insert_rowid(impl_->db);
}

bool TaskStore::updateTask(const StoredTask& record, TimeMs now) {
  std::lock_guard lock(impl_->mutex);
  Statement s(*impl_,
              "UPDATE tasks SET type = ?, start_location = ?, destination = ?, window_start = ?, "
              "window_end = ?, object = ?, owner_name = ?, owner_email = ?, message = ?, stops = ?, "
              "priority = ?, status = ?, robot = ?, planned_start = ?, planned_end = ?, "
              "actual_start = ?, actual_end = ?, updated = ? WHERE id = ?");
  bindTaskFields(s, record.task);
  s.bind(record.actual_start).bind(record.actual_end).bind(now).bind(record.task.id).run();
  return sqlite3_changes(impl_->db) > 0;
}

bool TaskStore::setPin(TaskId id, const std::string& pin, const std::string& robot, TimeMs now) {
  std::lock_guard lock(impl_->mutex);
  Statement(*impl_, "UPDATE tasks SET pin = ?, pin_robot = ?, updated = ? WHERE id = ?")
      .bind(pin)
      .bind(robot)
      .bind(now)
      .bind(id)
      .run();
  return sqlite3_changes(impl_->db) > 0;
}

bool TaskStore::updatePlan(const Task& task, TimeMs now) {
  std::lock_guard lock(impl_->mutex);
  Statement(*impl_,
            "UPDATE tasks SET status = ?, robot = ?, planned_start = ?, planned_end = ?, updated = ? WHERE id = ?")
      .bind(toString(task.status))
      .bind(task.robot)
      .bind(task.planned_start)
      .bind(task.planned_end)
      .bind(now)
      .bind(task.id)
      .run();
  return sqlite3_changes(impl_->db) > 0;
}

std::optional<StoredTask> TaskStore::getTask(TaskId id) const {
  std::lock_guard lock(impl_->mutex);
  Statement s(*impl_, std::string("SELECT ") + kTaskColumns + " FROM tasks WHERE id = ?");
  s.bind(id);
  if (!s.step()) return std::nullopt;
  return readTask(*impl_, s);
}

std::vector<StoredTask> TaskStore::listTasks(const TaskFilter& filter) const {
  std::lock_guard lock(impl_->mutex);
  std::string sql = std::string("SELECT ") + kTaskColumns + " FROM tasks WHERE 1";
  if (filter.robot) sql += " AND robot = ?";
  if (!filter.statuses.empty()) {
    sql += " AND status IN (?";
    for (std::size_t i = 1; i < filter.statuses.size(); ++i) sql += ", ?";
    sql += ")";
  }
  sql += " ORDER BY id";
  Statement s(*impl_, sql);
  if (filter.robot) s.bind(*filter.robot);
  for (const auto status : filter.statuses) s.bind(toString(status));
  std::vector<StoredTask> tasks;
  while (s.step()) tasks.push_back(readTask(*impl_, s));
  return tasks;
}

std::vector<StoredTask> TaskStore::openTasks() const {
  return listTasks(
      {.robot = std::nullopt, .statuses = {TaskStatus::Pending, TaskStatus::Scheduled, TaskStatus::Active}});
}

std::int64_t TaskStore::appendEvent(TaskId task, TimeMs time, std::string_view kind, std::string_view robot,
                                    std::string_view detail) {
  std::lock_guard lock(impl_->mutex);
  Statement(*impl_, "INSERT INTO task_events (task, time, kind, robot, detail) VALUES (?, ?, ?, ?, ?)")
      .bind(task)
      .bind(time)
      .bind(kind)
      .bind(robot)
      .bind(detail)
      .run();
  return sqlite3_last_insert_rowid(impl_->db);
}

std::vector<TaskLogEntry> TaskStore::events(TaskId task) const {
  std::lock_guard lock(impl_->mutex);
  Statement s(*impl_, "SELECT seq, task, time, kind, robot, detail FROM task_events WHERE task = ? ORDER BY seq");
  s.bind(task);
  std::vector<TaskLogEntry> entries;
  while (s.step()) entries.push_back({s.integer(0), s.integer(1), s.integer(2), s.text(3), s.text(4), s.text(5)});
  return entries;
}

void TaskStore::upsertUser(const User& user) {
  std::lock_guard lock(impl_->mutex);
  Statement(*impl_,
            "INSERT INTO users (name, email, role) VALUES (?, ?, ?) ON CONFLICT (name) DO UPDATE "
            "SET name = excluded.name, email = excluded.email, role = excluded.role")
      .bind(user.name)
      .bind(user.email)
      .bind(toString(user.role))
      .run();
}

namespace {
User readUser(const Database& store, const Statement& s) {
  const auto role = parseUserRole(s.text(2));
  if (!role) throw StoreError(store.path.string() + ": user '" + s.text(0) + "': unknown role");
  return {s.text(0), s.text(1), *role};
}
}  // namespace

std::optional<User> TaskStore::findUser(std::string_view name) const {
  std::lock_guard lock(impl_->mutex);
  Statement s(*impl_, "SELECT name, email, role FROM users WHERE name = ?");
  s.bind(name);
  if (!s.step()) return std::nullopt;
  return readUser(*impl_, s);
}

std::vector<User> TaskStore::listUsers() const {
  std::lock_guard lock(impl_->mutex);
  Statement s(*impl_, "SELECT name, email, role FROM users ORDER BY name");
  std::vector<User> users;
  while (s.step()) users.push_back(readUser(*impl_, s));
  return users;
}

std::int64_t TaskStore::enqueueNotice(const NewNotice& notice, TimeMs now) {
  std::lock_guard lock(impl_->mutex);
  Statement(*impl_,
            "INSERT INTO outbox (to_name, to_address, subject, body, created, next_attempt) "
            "VALUES (?, ?, ?, ?, ?, ?)")
      .bind(notice.to_name)
      .bind(notice.to_address)
      .bind(notice.subject)
      .bind(notice.body)
      .bind(now)
      .bind(now)
      .run();
  return sqlite3_last_insert_rowid(impl_->db);
}

std::vector<Notice> TaskStore::dueNotices(TimeMs now, std::size_t limit) const {
  std::lock_guard lock(impl_->mutex);
  Statement s(*impl_, std::string("SELECT ") + kNoticeColumns +
                          " FROM outbox WHERE delivered IS NULL AND next_attempt <= ? "
                          "ORDER BY next_attempt, id LIMIT ?");
  s.bind(now).bind(static_cast<std::int64_t>(limit));
  std::vector<Notice> notices;
  while (s.step()) notices.push_back(readNotice(s));
  return notices;
}

std::optional<Notice> TaskStore::getNotice(std::int64_t id) const {
  std::lock_guard lock(impl_->mutex);
  Statement s(*impl_, std::string("SELECT ") + kNoticeColumns + " FROM outbox WHERE id = ?");
  s.bind(id);
  if (!s.step()) return std::nullopt;
  return readNotice(s);
}

std::size_t TaskStore::undeliveredCount() const {
  std::lock_guard lock(impl_->mutex);
  Statement s(*impl_, "SELECT count(*) FROM outbox WHERE delivered IS NULL");
  s.step();
  return static_cast<std::size_t>(s.integer(0));
}

void TaskStore::markDelivered(std::int64_t id, TimeMs now) {
  std::lock_guard lock(impl_->mutex);
  Statement(*impl_, "UPDATE outbox SET delivered = ? WHERE id = ?").bind(now).bind(id).run();
}

void TaskStore::markFailed(std::int64_t id, TimeMs now, std::string_view error, const Backoff& backoff) {
  transaction([&] {
    Statement read(*impl_, "SELECT attempts FROM outbox WHERE id = ?");
    read.bind(id);
    if (!read.step()) return;
    const int failures = static_cast<int>(read.integer(0)) + 1;
    Statement(*impl_, "UPDATE outbox SET attempts = ?, last_error = ?, next_attempt = ? WHERE id = ?")
        .bind(failures)
        .bind(error)
        .bind(now + backoff.delayAfter(failures))
        .bind(id)
        .run();
  });
}

void TaskStore::rememberReply(std::string_view client, std::string_view request, std::string_view reply, TimeMs now) {
  std::lock_guard lock(impl_->mutex);
  Statement(*impl_, "INSERT OR REPLACE INTO requests (client, request, reply, created) VALUES (?, ?, ?, ?)")
      .bind(client)
      .bind(request)
      .bindBlob(reply)
      .bind(now)
      .run();
}

std::optional<std::string> TaskStore::findReply(std::string_view client, std::string_view request) const {
  std::lock_guard lock(impl_->mutex);
  Statement s(*impl_, "SELECT reply FROM requests WHERE client = ? AND request = ?");
  s.bind(client).bind(request);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

std::size_t TaskStore::forgetRepliesBefore(TimeMs before) {
  std::lock_guard lock(impl_->mutex);
  Statement(*impl_, "DELETE FROM requests WHERE created < ?").bind(before).run();
  return static_cast<std::size_t>(sqlite3_changes(impl_->db));
}

}  // namespace cobot::store
