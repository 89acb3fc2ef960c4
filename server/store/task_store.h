// The server's task database: every booked task with its status, robot, planned and actual
// times; an append-only event log per task; the users (name, email, role); the outbox of email
// notices with their delivery attempts; and the replies already sent per client request, so a
// duplicate request is answered again instead of booking twice. The accounts' passwords, tokens
// and the audit log are tables of the same file, reached through AccountStore (account_store.h).
//
// One SQLite file with a versioned schema (forward migrations applied on open), WAL journal and
// synchronous=FULL: whatever a call (or a transaction()) has returned from is on disk and
// survives kill -9. Every method is safe to call from several threads; a transaction() holds the
// store for its whole body. SQLite failures (I/O, corrupt file, newer schema) throw StoreError
// naming the file; expected outcomes (no such task, no such user) are values.
#pragma once

#include "common/task.h"
#include "common/time.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cobot::store {

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A task as the database holds it: the task itself plus what only the server tracks.
struct StoredTask {
  Task task;
  std::optional<TimeMs> actual_start;
  std::optional<TimeMs> actual_end;
  TimeMs created = 0;
  TimeMs updated = 0;
  // What the scheduler may not change (the booking service's Pin, kept as text): "" none,
  // "robot" (its robot), "first" (its robot, and first in its schedule), with that robot.
  std::string pin;
  std::string pin_robot;
  bool operator==(const StoredTask&) const = default;
};

struct TaskFilter {
  std::optional<std::string> robot;  // exact robot id; "" selects tasks with no robot
  std::vector<TaskStatus> statuses;  // empty: any status
};

// One line of a task's history ("booked", "scheduled", "started", "cancelled", ...). The store
// does not interpret kinds; it keeps them in the order they were appended.
struct TaskLogEntry {
  std::int64_t seq = 0;  // rising over the whole database
  TaskId task = 0;
  TimeMs time = 0;
  std::string kind;
  std::string robot;
  std::string detail;
  bool operator==(const TaskLogEntry&) const = default;
};

enum class UserRole { User, Administrator };
std::string_view toString(UserRole role);                      // "user", "administrator"
std::optional<UserRole> parseUserRole(std::string_view text);  // any case

// Names are unique ignoring ASCII case ("alice" finds "Alice"); non-ASCII letters compare exactly.
struct User {
  std::string name;
  std::string email;
  UserRole role = UserRole::User;
  bool operator==(const User&) const = default;
};

// What a caller puts into the outbox; the message itself is composed at delivery time.
struct NewNotice {
  std::string to_name;
  std::string to_address;
  std::string subject;
  std::string body;  // plain text, UTF-8, '\n' line ends
};

struct Notice {
  std::int64_t id = 0;
  std::string to_name;
  std::string to_address;
  std::string subject;
  std::string body;
  TimeMs created = 0;
  int attempts = 0;  // failed delivery attempts so far
  TimeMs next_attempt = 0;
  std::optional<TimeMs> delivered;
  std::string last_error;
  bool operator==(const Notice&) const = default;
};

// Exponential back-off between delivery attempts: initial, initial*factor, ... capped at max.
// There is no last attempt: a notice is retried until it is delivered.
struct Backoff {
  TimeMs initial = 30 * kSecondMs;
  double factor = 2.0;
  TimeMs max = kHourMs;
  // The wait after the n-th consecutive failure (n >= 1).
  TimeMs delayAfter(int failures) const;
};

class TaskStore {
 public:
  static constexpr int kSchemaVersion = 3;

  // Opens or creates the database at `path` and migrates it to kSchemaVersion. Throws StoreError
  // (with the path and SQLite's reason) when the file cannot be opened or written, is not a
  // database, or has a schema newer than this program knows.
  static TaskStore open(const std::filesystem::path& path);

  TaskStore(TaskStore&&) noexcept;
  TaskStore& operator=(TaskStore&&) noexcept;
  ~TaskStore();

  const std::filesystem::path& path() const;
  int schemaVersion() const;

  // Runs `body` as one transaction: all of its writes commit together (durably) when it returns,
  // none of them if it throws (the exception propagates). A nested call is a savepoint: if it
  // throws, only its own writes are undone, and they commit with the outermost transaction.
  void transaction(const std::function<void()>& body);

  // Tasks. insertTask ignores task.id and returns the new one; created = updated = now.
  TaskId insertTask(const Task& task, TimeMs now, const std::string& pin = "", const std::string& pin_robot = "");
  // Writes every field of record.task (found by its id) and the actual times; updated = now,
  // created is kept. False if there is no such task.
  bool updateTask(const StoredTask& record, TimeMs now);
  // Writes only a task's plan -- status, robot, planned start and end -- and updated = now;
  // everything the booking said and the actual times are kept. False if there is no such task.
  bool updatePlan(const Task& task, TimeMs now);
  // Sets a task's pin (StoredTask::pin); false when there is no such task.
  bool setPin(TaskId id, const std::string& pin, const std::string& robot, TimeMs now);
  std::optional<StoredTask> getTask(TaskId id) const;
  std::vector<StoredTask> listTasks(const TaskFilter& filter = {}) const;  // by id
  // Pending, scheduled and active tasks: what the scheduler works on after a restart.
  std::vector<StoredTask> openTasks() const;

  // Event log.
  std::int64_t appendEvent(TaskId task, TimeMs time, std::string_view kind, std::string_view robot,
                           std::string_view detail);
  std::vector<TaskLogEntry> events(TaskId task) const;  // in the order appended

  // Users. upsertUser replaces email and role of the user with that name (any case) and keeps
  // the spelling given last.
  void upsertUser(const User& user);
  std::optional<User> findUser(std::string_view name) const;
  std::vector<User> listUsers() const;  // by name, ignoring case

  // Outbox. A new notice is due at once.
  std::int64_t enqueueNotice(const NewNotice& notice, TimeMs now);
  // Undelivered notices with next_attempt <= now, the most overdue first.
  std::vector<Notice> dueNotices(TimeMs now, std::size_t limit = 100) const;
  std::optional<Notice> getNotice(std::int64_t id) const;
  std::size_t undeliveredCount() const;
  void markDelivered(std::int64_t id, TimeMs now);
  // Counts a failed attempt, keeps `error`, and sets the next attempt to now + backoff's delay.
  void markFailed(std::int64_t id, TimeMs now, std::string_view error, const Backoff& backoff);

  // Replies per (client, request). Store the reply in the same transaction() as the task it
  // reports, so that a duplicate request either finds both or neither.
  void rememberReply(std::string_view client, std::string_view request, std::string_view reply, TimeMs now);
  std::optional<std::string> findReply(std::string_view client, std::string_view request) const;
  // Drops replies remembered before `before`; returns how many.
  std::size_t forgetRepliesBefore(TimeMs before);

 private:
  friend class AccountStore;  // the account tables of the same database (account_store.h)
  struct Impl;
  explicit TaskStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::store
