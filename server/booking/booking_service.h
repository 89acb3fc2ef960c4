// The scheduling agent's core (the paper's sections Task Execution and Interruption, Dealing
// with Interruption, Task Rescheduling): validates and books tasks in the three modes
// (window, NEW_TASK_NOW, NEW_TASK_LATER), stores them durably before replying (the bookings
// that arrive together share one commit), inserts each booking into the schedule and re-solves
// it on every cancel, completion, failure, lost robot and late robot, cancels what the
// caller's authorizer allows (authorization.h: accounts decide who may), and queues the owner's
// email notices. It hands out
// each robot's schedule with a rising revision whenever it changed.
//
// Single-threaded: the DDS adapter calls it from one worker thread. No middleware, no clock:
// every call takes `now`.
#pragma once

#include "common/booking.h"
#include "common/fleet.h"
#include "common/map.h"
#include "common/throttle.h"
#include "common/travel_oracle.h"
#include "server/booking/authorization.h"
#include "server/booking/fleet_state.h"
#include "server/booking/fleet_tracker.h"
#include "server/booking/planning.h"
#include "server/booking/schedule_publisher.h"
#include "server/scheduling/checker.h"
#include "server/scheduling/solver.h"
#include "server/store/task_store.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace cobot::server {

struct ServiceOptions {
  std::string server_name = "cobot-server";
  scheduling::ServiceTimes service_times;
  TaskLimits limits;
  // A booking is answered after the fast insertion path with this heuristic budget at most.
  std::chrono::milliseconds booking_budget{150};
  // Re-solves (cancel, completion, lost robot, improve()) use the automatic solver choice
  // (the exact MIP where the size allows) with this budget.
  std::chrono::milliseconds replan_budget{1000};
  // A robot whose ETA for its current task is this much later than planned triggers a re-plan.
  TimeMs late_threshold = 60 * kSecondMs;
  // Window end given to NEW_TASK_NOW / NEW_TASK_LATER bookings that come without one.
  TimeMs default_window = kHourMs;
  // A robot whose liveliness is lost keeps its tasks this long (fleet time): a robot process
  // that restarts picks its schedule up again; one that stays away has its tasks re-planned.
  TimeMs robot_lost_grace = 15 * kSecondMs;
  // A planned time that moved by less than this is neither written to the store again nor sent
  // to the robot again. A plan starts at `now`, so every re-plan moves every planned time of a
  // busy or idle robot a little; rewriting all open tasks and schedules for that made each
  // booking cost a write per open task. Robots time their departure to the second anyway.
  TimeMs plan_tolerance = kSecondMs;
  // A booking that finds another task no longer fitting the plan (the plan went stale) re-plans
  // everything first, with the re-plan's budget. At most once in this much fleet time: within
  // it such a booking is refused (try again), so that a stream of bookings against a plan that
  // keeps going stale (a task without slack while time passes) cannot keep the server re-planning.
  TimeMs stale_replan_gap = 5 * kSecondMs;
  // A task query answers with the newest this many tasks at most (the wire's limit,
  // common/dds/limits.h kMaxTasksPerReply) and says so in its reason.
  std::size_t max_query_tasks = 10'000;
};

class BookingService {
 public:
  BookingService(const TravelOracle& oracle, store::TaskStore& store, std::vector<RobotState> robots,
                 ServiceOptions options = {});

  // After a (re)start: reloads the open tasks and their pins, re-solves, and marks every
  // robot's schedule for publishing.
  void restore(TimeMs now);

  // Books the requests in their order, each decided exactly as book() would decide it after
  // the ones before it, and stores all of their tasks, events, plan changes and remembered
  // replies in ONE durable transaction; the replies (in request order) are returned only once
  // it has committed, so an accepted booking is on disk before anybody can hear of it.
  // If that commit fails, nothing of the batch is kept (store and memory are as before it) and
  // its requests are booked again one at a time: a request whose own commit fails gets an Error
  // reply, is not stored and not remembered (the client's repeat is a fresh try). A request id
  // seen before -- earlier in the same batch or in an earlier one -- gets the reply its first
  // copy got.
  std::vector<BookingReply> bookBatch(const std::vector<BookingRequest>& requests, TimeMs now);
  // A batch of one.
  BookingReply book(const BookingRequest& request, TimeMs now);
  // Cancels the task (request.task_id, or the current task of request.robot) if `authorize`
  // allows it for that task; a refusal is logged with the task and answered Unauthorized.
  CancelReply cancel(const CancelRequest& request, TimeMs now, const CancelAuthorizer& authorize);
  QueryReply query(const QueryRequest& request, TimeMs now) const;

  void onStatus(const RobotStatus& status, TimeMs now);
  // Applies a robot's task event idempotently: an event for a finished task, one heard before
  // (the same kind, robot, stamp and detail are in the task's log) or a preemption of a task
  // that is not running changes nothing; an event from a robot the task is not assigned to is
  // refused (counted, and logged at a limited rate). Events are logged at the robot's stamp.
  void onEvent(const TaskEvent& event, TimeMs now);
  // Events refused since the start because their robot does not have the task.
  std::uint64_t refusedEvents() const { return refused_events_; }
  // Who hears of a refused forgery (an event for a task not assigned to the robot that sent
  // it): the identity it came from, what it was and the details, at most a few a minute per
  // kind (the rest are counted in the next one): the server's audit log (RequestGate sets it).
  using ForgeryReport =
      std::function<void(const std::string& identity, const std::string& what, const std::string& detail, TimeMs now)>;
  void onForgery(ForgeryReport report) { forgery_report_ = std::move(report); }
  // Starts the grace period of a robot that went silent; tick() ends it.
  void onRobotLost(const std::string& robot, TimeMs now);
  // Periodic work: robots silent for longer than the grace period are given up, and so are
  // configured robots never heard from within the grace period after the start (restore(), or
  // the first tick()).
  void tick(TimeMs now);

  // Runs the exact/automatic solver on the whole open set; keeps the result if it is better.
  // The adapter calls it when requests are quiet and something changed since the last call,
  // and sets `stop` when a request arrives, so a long solve never delays a reply.
  bool improve(TimeMs now, const std::atomic<bool>* stop = nullptr);
  bool wantsImprovement() const { return dirty_since_improve_; }

  // The schedules that changed since the last call, each with its new revision.
  std::vector<RobotSchedule> takeChangedSchedules(TimeMs now);

  const std::map<std::string, RobotState>& robots() const { return fleet_.robots(); }
  // The solver behind the latest plan ("insertion", "heuristic", "mip", ...).
  const std::string& lastSolver() const { return last_solver_; }

 private:
  // What the store holds of a task's plan (savePlan() compares the plan in memory with it).
  struct SavedPlan {
    TaskStatus status = TaskStatus::Pending;
    std::string robot;
    TimeMs planned_start = 0;
    TimeMs planned_end = 0;
  };
  struct OpenTask {
    Task task;
    Pin pin = Pin::None;
    std::string pin_robot;
    SavedPlan saved;
  };

  static SavedPlan planOf(const Task& task);
  std::optional<BookingReply> rememberedBooking(const BookingRequest& request) const;
  // bookBatch's one attempt: the replies, or nullopt (with `failure` set) after a rollback.
  std::optional<std::vector<BookingReply>> commitBatch(const std::vector<BookingRequest>& requests, TimeMs now,
                                                       std::string& failure);
  // One booking's decision and its writes, inside the batch's transaction.
  BookingReply decide(const BookingRequest& request, TimeMs now);
  BookingReply finish(const BookingRequest& request, BookingReply reply, TimeMs now);
  BookingReply bookValidated(const BookingRequest& request, Task task, TimeMs now, bool after_replan = false);
  // The solve options of a booking: booking_budget for the solve, and as much for an offer.
  scheduling::SolveOptions bookingSolveOptions() const;
  // A refused NEW_TASK_NOW booking's offer: when its robot could start the task without an
  // interruption, as an after-current booking on it (checked the same way), into the reply.
  void offerAfterCurrent(const BookingRequest& request, const Task& task, TimeMs now, BookingReply& reply);
  std::optional<TaskId> currentTaskOf(const std::string& robot) const;
  bool alreadyLogged(TaskId id, std::string_view kind, const std::string& robot, TimeMs at,
                     const std::string& detail) const;
  // Re-solves all open tasks; tasks that no longer fit are failed with a notice.
  void replan(TimeMs now, const std::string& why, bool exact);
  // Takes the solution (of the tasks in open_) as the plan in memory; savePlan() writes it.
  void adopt(const scheduling::Solution& solution, const std::string& why);
  // Writes the plan of every open task whose plan differs from the saved one (by the robot, the
  // status or a planned time moved by plan_tolerance or more), in one transaction or as part of
  // the caller's: a batch of bookings writes a task that moved several times only once.
  void savePlan(TimeMs now);
  void failTask(TaskId id, const std::string& reason, TimeMs now, bool infeasible);
  // A task's one way to a terminal state: the status and the end time (at `at`, fleet time)
  // stored, the event logged (`event`, by `robot`, with `detail`), the owner's notice queued
  // when `notice` makes one, and the caller's `also` writes, all in one transaction; then the
  // task leaves the open set. The caller re-plans when it should.
  void endTask(store::StoredTask& stored, TaskStatus status, TimeMs at, TimeMs now, const std::string& event,
               const std::string& robot, const std::string& detail,
               const std::function<std::optional<store::NewNotice>(const Task&)>& notice,
               const std::function<void()>& also = {});
  void removeOpen(TaskId id);
  // A robot given up: its tasks lose their pins to it (one carrying its object fails) and are
  // re-planned on the others.
  void giveUpRobot(const std::string& robot, TimeMs now);
  // The problem of the open tasks (with the trial task, if any, named for the client).
  PlanningProblem build(TimeMs now) const;

  const TravelOracle& oracle_;
  const Map& map_;
  store::TaskStore& store_;
  ServiceOptions options_;
  Planner planner_;
  FleetTracker fleet_;
  SchedulePublisher publisher_;
  std::map<TaskId, OpenTask> open_;
  scheduling::Schedule schedule_;
  std::string last_solver_;
  bool dirty_since_improve_ = false;
  TimeMs last_late_replan_ = 0;
  std::optional<TimeMs> last_stale_replan_;  // fleet time of the last re-plan a booking asked for
  std::uint64_t refused_events_ = 0;
  log::Throttle refusals_;
  ForgeryReport forgery_report_;
};

}  // namespace cobot::server
