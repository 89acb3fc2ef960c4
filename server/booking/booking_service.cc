#include "server/booking/booking_service.h"

#include "common/log.h"
#include "server/notify/notices.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace cobot::server {
namespace {

using nlohmann::json;

// The id a booking's task has while it is being tried, before the store gives it one.
constexpr TaskId kTrialId = -1;

std::string replyKey(std::string_view kind, std::string_view request_id) {
  return std::string(kind) + ":" + std::string(request_id);
}

// What identifies a request's content, so that a request id used again for other content is
// told apart from a client's resend: FNV-1a over every field, each with its length.
class Fingerprint {
 public:
  Fingerprint& add(std::string_view text) {
    add(static_cast<std::int64_t>(text.size()));
    for (unsigned char c : text) mix(c);
    return *this;
  }
  Fingerprint& add(std::int64_t value) {
    for (int i = 0; i < 8; ++i) mix(static_cast<unsigned char>(static_cast<std::uint64_t>(value) >> (8 * i)));
    return *this;
  }
  std::string hex() const {
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(hash_));
    return out;
  }

 private:
  void mix(unsigned char c) { hash_ = (hash_ ^ c) * 0x100000001b3ULL; }
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

std::string fingerprintOf(const BookingRequest& r) {
  const Task& t = r.task;
  Fingerprint f;
  f.add(static_cast<std::int64_t>(r.mode)).add(r.robot).add(static_cast<std::int64_t>(t.type)).add(t.start_location);
  f.add(t.destination).add(t.window_start).add(t.window_end).add(t.object).add(t.owner_name).add(t.owner_email);
  f.add(t.message).add(static_cast<std::int64_t>(t.priority)).add(static_cast<std::int64_t>(t.stops.size()));
  for (const auto& stop : t.stops) f.add(stop.place).add(static_cast<std::int64_t>(stop.action)).add(stop.object);
  return f.hex();
}

std::string fingerprintOf(const CancelRequest& r) {
  return Fingerprint().add(r.task_id).add(r.robot).add(r.requester).hex();
}

// Remembered replies are written whatever bytes a reason echoes.
std::string dumped(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

constexpr const char* kReusedRequestId = "request id reused with different content";

json toJson(const BookingReply& r) {
  return {{"status", static_cast<int>(r.status)},
          {"reason", r.reason},
          {"field", r.field},
          {"task_id", r.task_id},
          {"robot", r.robot},
          {"planned_start", r.planned_start},
          {"planned_end", r.planned_end},
          {"earliest_fit", r.earliest_fit},
          {"earliest_fit_proven", r.earliest_fit_proven},
          {"no_fit_reason", r.no_fit_reason}};
}

BookingReply fromJson(const json& j, const BookingRequest& request) {
  BookingReply r;
  r.client_id = request.client_id;
  r.request_id = request.request_id;
  r.status = static_cast<ReplyStatus>(j.at("status").get<int>());
  r.reason = j.at("reason");
  r.field = j.at("field");
  r.task_id = j.at("task_id");
  r.robot = j.at("robot");
  r.planned_start = j.at("planned_start");
  r.planned_end = j.at("planned_end");
  r.earliest_fit = j.at("earliest_fit");
  r.earliest_fit_proven = j.value("earliest_fit_proven", false);  // replies remembered before these existed
  r.no_fit_reason = j.value("no_fit_reason", "");
  return r;
}

json toJson(const CancelReply& r) {
  return {{"status", static_cast<int>(r.status)},
          {"reason", r.reason},
          {"field", r.field},
          {"task_id", r.task_id},
          {"owner", r.owner_name}};
}

CancelReply fromJson(const json& j, const CancelRequest& request) {
  CancelReply r;
  r.client_id = request.client_id;
  r.request_id = request.request_id;
  r.status = static_cast<ReplyStatus>(j.at("status").get<int>());
  r.reason = j.at("reason");
  r.field = j.value("field", "");
  r.task_id = j.at("task_id");
  r.owner_name = j.at("owner");
  return r;
}

template <typename Reply, typename Request>
Reply replyTo(const Request& request, ReplyStatus status, std::string reason, std::string field = {}) {
  Reply r;
  r.client_id = request.client_id;
  r.request_id = request.request_id;
  r.status = status;
  r.reason = std::move(reason);
  r.field = std::move(field);
  return r;
}

BookingReply makeReply(const BookingRequest& request, ReplyStatus status, std::string reason, std::string field = {}) {
  return replyTo<BookingReply>(request, status, std::move(reason), std::move(field));
}

// The replies a client's requests got, remembered durably under (client, kind, request id) with
// the request's fingerprint, for every request kind the service de-duplicates: a repeat gets the
// first reply, a request id used again for another request is refused, a request without an id
// is never remembered.
const char* kindOf(const BookingRequest&) { return "book"; }
const char* kindOf(const CancelRequest&) { return "cancel"; }

template <typename Request>
bool rememberable(const Request& request) {
  return !request.client_id.empty() && !request.request_id.empty();
}

template <typename Reply, typename Request>
std::optional<Reply> recall(const store::TaskStore& store, const Request& request) {
  if (!rememberable(request)) return std::nullopt;
  const auto text = store.findReply(request.client_id, replyKey(kindOf(request), request.request_id));
  if (!text) return std::nullopt;
  const json j = json::parse(*text);
  // Replies remembered before fingerprints were kept have none: those are answered as before.
  if (j.contains("request") && j["request"] != fingerprintOf(request)) {
    log::warn("{} {} of {}: {}", kindOf(request), request.request_id, request.client_id, kReusedRequestId);
    return replyTo<Reply>(request, ReplyStatus::Invalid, kReusedRequestId, "request_id");
  }
  return fromJson(j, request);
}

template <typename Reply, typename Request>
void remember(store::TaskStore& store, const Request& request, const Reply& reply, TimeMs now) {
  if (!rememberable(request)) return;
  json j = toJson(reply);
  j["request"] = fingerprintOf(request);
  store.rememberReply(request.client_id, replyKey(kindOf(request), request.request_id), dumped(j), now);
}

std::string pinDetail(Pin pin, const std::string& robot) {
  switch (pin) {
    case Pin::None: return "pin=none";
    case Pin::Robot: return "pin=robot robot=" + robot;
    case Pin::RobotFirst: return "pin=first robot=" + robot;
  }
  return "pin=none";
}

// A pin as the store keeps it (store::StoredTask::pin).
std::string pinText(Pin pin) {
  switch (pin) {
    case Pin::None: return "";
    case Pin::Robot: return "robot";
    case Pin::RobotFirst: return "first";
  }
  return "";
}
Pin pinFromText(const std::string& text) {
  if (text == "first") return Pin::RobotFirst;
  if (text == "robot") return Pin::Robot;
  return Pin::None;
}

}  // namespace

BookingService::BookingService(const TravelOracle& oracle, store::TaskStore& store, std::vector<RobotState> robots,
                               ServiceOptions options)
    : oracle_(oracle),
      map_(oracle.map()),
      store_(store),
      options_(std::move(options)),
      planner_(oracle, options_.service_times),
      fleet_(std::move(robots), options_.robot_lost_grace),
      publisher_(options_.plan_tolerance) {}

PlanningProblem BookingService::build(TimeMs now) const {
  std::vector<PlannedTaskInput> tasks;
  for (const auto& [id, o] : open_) tasks.push_back({o.task, o.pin, o.pin_robot});
  PlanningProblem built = planner_.build(now, fleet_.list(), tasks);
  // The client hears of the task it is booking, which has no id yet, as "this task".
  for (auto& t : built.problem.tasks)
    if (t.id == kTrialId) t.name = "this task";
  return built;
}

BookingService::SavedPlan BookingService::planOf(const Task& task) {
  return {task.status, task.robot, task.planned_start, task.planned_end};
}

void BookingService::restore(TimeMs now) {
  open_.clear();
  for (const auto& stored : store_.openTasks()) {
    const Pin pin = pinFromText(stored.pin);
    open_[stored.task.id] = OpenTask{stored.task, pin, pin == Pin::None ? "" : stored.pin_robot, planOf(stored.task)};
  }
  publisher_.restart(now);
  fleet_.start(now);
  log::info("restored {} open tasks for {} robots", open_.size(), fleet_.robots().size());
  replan(now, "restart", true);
}

std::optional<BookingReply> BookingService::rememberedBooking(const BookingRequest& request) const {
  return recall<BookingReply>(store_, request);
}

BookingReply BookingService::finish(const BookingRequest& request, BookingReply reply, TimeMs now) {
  remember(store_, request, reply, now);
  return reply;
}

std::optional<TaskId> BookingService::currentTaskOf(const std::string& robot) const {
  for (const auto& [id, o] : open_)
    if (o.task.status == TaskStatus::Active && o.task.robot == robot) return id;
  const RobotState* state = fleet_.find(robot);
  if (state && state->current_task && open_.count(state->current_task)) return state->current_task;
  return std::nullopt;
}

BookingReply BookingService::book(const BookingRequest& request, TimeMs now) {
  return bookBatch({request}, now).front();
}

std::vector<BookingReply> BookingService::bookBatch(const std::vector<BookingRequest>& requests, TimeMs now) {
  std::string failure;
  if (auto replies = commitBatch(requests, now, failure)) return *replies;
  std::vector<BookingReply> replies;
  if (requests.size() == 1) {
    replies.push_back(makeReply(requests.front(), ReplyStatus::Error, "server error: " + failure));
    return replies;
  }
  // One request may be what broke the batch: each gets its own commit, so only the requests
  // that fail on their own are refused.
  log::warn("a batch of {} bookings could not be committed ({}); booking them one at a time", requests.size(), failure);
  for (const auto& request : requests) {
    auto one = commitBatch({request}, now, failure);
    replies.push_back(one ? one->front() : makeReply(request, ReplyStatus::Error, "server error: " + failure));
  }
  return replies;
}

std::optional<std::vector<BookingReply>> BookingService::commitBatch(const std::vector<BookingRequest>& requests,
                                                                     TimeMs now, std::string& failure) {
  // What the batch changes in memory, to put back if its transaction does not commit.
  const std::map<TaskId, OpenTask> open_before = open_;
  const scheduling::Schedule schedule_before = schedule_;
  const std::string solver_before = last_solver_;
  const bool dirty_before = dirty_since_improve_;
  std::vector<BookingReply> replies;
  try {
    store_.transaction([&] {
      for (const auto& request : requests) replies.push_back(decide(request, now));
      savePlan(now);
    });
  } catch (const std::exception& e) {
    open_ = open_before;
    schedule_ = schedule_before;
    last_solver_ = solver_before;
    dirty_since_improve_ = dirty_before;
    failure = e.what();
    log::error("bookings not committed, nothing of them kept: {}", failure);
    return std::nullopt;
  }
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const auto& r = replies[i];
    if (r.status != ReplyStatus::Success) continue;
    const Task& t = requests[i].task;
    log::info("booked task {} ({} to {}) for {} on {}, planned {} .. {}", r.task_id, toString(t.type),
              t.destination.empty() ? std::string("stops") : t.destination, t.owner_name, r.robot,
              formatIso8601(r.planned_start), formatIso8601(r.planned_end));
  }
  return replies;
}

BookingReply BookingService::decide(const BookingRequest& request, TimeMs now) {
  if (auto again = rememberedBooking(request)) return *again;

  Task task = request.task;
  task.id = 0;
  task.status = TaskStatus::Pending;
  task.robot.clear();
  task.planned_start = task.planned_end = 0;
  if (task.priority == 0) task.priority = 1;
  // Before any arithmetic on the window: times outside the sane range could overflow it.
  if (auto error = checkWindowTimes(task, request.mode != BookingMode::Window))
    return finish(request, makeReply(request, ReplyStatus::Invalid, error->reason, error->field), now);

  if (request.mode != BookingMode::Window) {
    const RobotState* robot = fleet_.find(request.robot);
    if (request.robot.empty() || !robot)
      return finish(request,
                    makeReply(request, ReplyStatus::Invalid,
                              "unknown robot '" + request.robot + "': a '" + std::string(toString(request.mode)) +
                                  "' booking names the robot it is for",
                              "robot_id"),
                    now);
    if (!robot->alive)
      return finish(request,
                    makeReply(request, ReplyStatus::Infeasible, "robot '" + request.robot + "' is not available"), now);
    const TimeMs length =
        task.window_end > task.window_start ? task.window_end - task.window_start : options_.default_window;
    if (request.mode == BookingMode::Now) {
      task.window_start = now;  // Algorithm 1: T_new.start_time <- now
    } else {
      auto current = currentTaskOf(request.robot);
      const TimeMs current_end = current ? std::max(now, open_.at(*current).task.planned_end) : now;
      task.window_start = std::max({task.window_start, current_end, now});  // T_new.start_time <- T0.end_time
    }
    if (task.window_end <= task.window_start) task.window_end = task.window_start + length;
  }

  if (auto error = validateTask(task, map_, now, options_.limits))
    return finish(request, makeReply(request, ReplyStatus::Invalid, error->reason, error->field), now);
  canonicalizePlaces(task, map_);
  return bookValidated(request, std::move(task), now);
}

BookingReply BookingService::bookValidated(const BookingRequest& request, Task task, TimeMs now, bool after_replan) {
  OpenTask fresh{task, Pin::None, ""};
  fresh.task.id = kTrialId;
  std::optional<TaskId> preempted;

  if (request.mode == BookingMode::Now) {
    const RobotState& robot = *fleet_.find(request.robot);
    if (auto current = currentTaskOf(request.robot)) {
      if (!robot.carrying.empty()) {
        std::string objects;
        for (const auto& o : robot.carrying) objects += (objects.empty() ? "'" : ", '") + o + "'";
        BookingReply reply =
            makeReply(request, ReplyStatus::Infeasible,
                      "robot '" + request.robot + "' is carrying " + objects + " for task " + std::to_string(*current) +
                          " and cannot be interrupted before that delivery is done; "
                          "book it after the current task instead");
        offerAfterCurrent(request, task, now, reply);
        return finish(request, std::move(reply), now);
      }
      preempted = *current;
    }
    fresh.pin = Pin::RobotFirst;
    fresh.pin_robot = request.robot;
  } else if (request.mode == BookingMode::AfterCurrent) {
    fresh.pin = Pin::Robot;
    fresh.pin_robot = request.robot;
  }

  // The trial goes into open_ itself (copying every open task per booking was the costly
  // part); a refusal takes it out again.
  std::optional<OpenTask> preempted_before;
  if (preempted) {
    auto& old = open_.at(*preempted);
    preempted_before = old;
    old.task.status = TaskStatus::Scheduled;
    old.pin = Pin::Robot;
    old.pin_robot = request.robot;
  }
  open_[kTrialId] = fresh;
  const auto rollback = [&] {
    open_.erase(kTrialId);
    if (preempted_before) open_.at(*preempted) = *preempted_before;
  };
  const auto refuse = [&](BookingReply reply) {
    rollback();
    if (request.mode == BookingMode::Now && reply.status == ReplyStatus::Infeasible)
      offerAfterCurrent(request, task, now, reply);
    return finish(request, std::move(reply), now);
  };

  PlanningProblem built = build(now);
  if (built.unplannable.count(kTrialId))
    return refuse(makeReply(request, ReplyStatus::Infeasible, built.unplannable.at(kTrialId)));
  if (built.problem.robots.empty()) return refuse(makeReply(request, ReplyStatus::Infeasible, "no robot is available"));
  built.problem.new_task = kTrialId;

  scheduling::SolveOptions solve_options = bookingSolveOptions();
  // A preemption changes the robot's first task, so the current orders cannot simply be kept:
  // a re-solve that starts from them. Otherwise the new task is inserted into them.
  if (preempted) solve_options.previous = schedule_;
  // A refused now booking is offered when its robot could start it without an interruption
  // (refuse() does that), not a later "now".
  if (request.mode == BookingMode::Now) solve_options.offer_budget = std::chrono::milliseconds::zero();
  auto result = preempted ? scheduling::solve(built.problem, solve_options)
                          : scheduling::insertTask(built.problem, schedule_, kTrialId, solve_options);

  if (auto* invalid = std::get_if<scheduling::Invalid>(&result)) {
    log::error("scheduler rejected its own problem: {}", invalid->message());
    return refuse(makeReply(request, ReplyStatus::Error, "internal scheduling error: " + invalid->message()));
  }
  if (auto* infeasible = std::get_if<scheduling::Infeasible>(&result)) {
    if (!after_replan && !infeasible->tasks.empty() && infeasible->tasks.front() != kTrialId) {
      // Another task no longer fits (its window passed, its robot moved away): the plan is
      // stale, not this booking. Re-plan (which fails what no longer fits, as every re-plan
      // does) and try the booking once more. With the re-plan's full search and budget, not the
      // booking's: a heuristic cut short would fail tasks that still fit.
      if (last_stale_replan_ && now >= *last_stale_replan_ && now - *last_stale_replan_ < options_.stale_replan_gap) {
        BookingReply reply = makeReply(request, ReplyStatus::Infeasible,
                                       "the current plan no longer fits (" + infeasible->reason +
                                           ") and was re-planned moments ago: try again in a few seconds");
        return refuse(std::move(reply));
      }
      log::info("booking: the plan no longer fits ({}); re-planning first", infeasible->reason);
      last_stale_replan_ = now;
      rollback();
      replan(now, "a booking found the plan no longer fits", true);
      return bookValidated(request, std::move(task), now, true);
    }
    BookingReply reply = makeReply(request, ReplyStatus::Infeasible, infeasible->reason);
    reply.earliest_fit = infeasible->earliest_start.value_or(0);
    reply.earliest_fit_proven = infeasible->earliest_proven;
    reply.no_fit_reason = infeasible->no_offer;
    return refuse(std::move(reply));
  }

  auto& solution = std::get<scheduling::Solution>(result);
  // Stored with the batch's transaction (decide() runs inside it): the row, its events, the
  // plan and the remembered reply commit together or not at all.
  const TaskId id = store_.insertTask(fresh.task, now, pinText(fresh.pin), fresh.pin_robot);
  // Re-key the trial task under its real id everywhere.
  auto node = open_.extract(kTrialId);
  node.key() = id;
  OpenTask& entry = node.mapped();
  entry.task.id = id;
  entry.saved = planOf(fresh.task);
  open_.insert(std::move(node));
  for (auto& plan : solution.schedule.robots)
    for (auto& pt : plan.tasks)
      if (pt.id == kTrialId) pt.id = id;
  const OpenTask& booked = open_.at(id);
  store_.appendEvent(id, now, "booked", "",
                     pinDetail(booked.pin, booked.pin_robot) + " mode=" + std::string(toString(request.mode)) +
                         " by=" + task.owner_name);
  if (preempted) {
    store_.setPin(*preempted, pinText(Pin::Robot), request.robot, now);
    store_.appendEvent(*preempted, now, "preempted", request.robot, pinDetail(Pin::Robot, request.robot));
  }
  adopt(solution, "booking of task " + std::to_string(id));
  const Task& planned = booked.task;
  BookingReply reply = makeReply(request, ReplyStatus::Success, "");
  reply.task_id = id;
  reply.robot = planned.robot;
  reply.planned_start = planned.planned_start;
  reply.planned_end = planned.planned_end;
  return finish(request, reply, now);
}

scheduling::SolveOptions BookingService::bookingSolveOptions() const {
  scheduling::SolveOptions o;
  o.budget = options_.booking_budget;
  o.offer_budget = options_.booking_budget;
  return o;
}

void BookingService::offerAfterCurrent(const BookingRequest& request, const Task& task, TimeMs now,
                                       BookingReply& reply) {
  // As decide() books an after-current booking: pinned to the robot, from the end of its
  // current task, with the window's length.
  OpenTask trial{task, Pin::Robot, request.robot};
  trial.task.id = kTrialId;
  const auto current = currentTaskOf(request.robot);
  const TimeMs from = std::max({task.window_start, now, current ? open_.at(*current).task.planned_end : now});
  trial.task.window_end = from + (task.window_end - task.window_start);
  trial.task.window_start = from;
  open_[kTrialId] = trial;
  PlanningProblem built = build(now);
  open_.erase(kTrialId);
  if (built.unplannable.count(kTrialId) || built.problem.robots.empty()) return;
  const auto result = scheduling::insertTask(built.problem, schedule_, kTrialId, bookingSolveOptions());
  if (std::holds_alternative<scheduling::Solution>(result)) {
    reply.earliest_fit = from;  // it fits right after the current task: nothing earlier without an interruption
    reply.earliest_fit_proven = true;
  } else if (const auto* infeasible = std::get_if<scheduling::Infeasible>(&result)) {
    reply.earliest_fit = infeasible->earliest_start.value_or(0);
    reply.earliest_fit_proven = infeasible->earliest_proven;
    reply.no_fit_reason = infeasible->no_offer;
  }
  if (reply.earliest_fit) {
    reply.reason +=
        "; " + request.robot + " could start it " + (reply.earliest_fit_proven ? "" : "(the earliest found) ") +
        "from " + formatIso8601(reply.earliest_fit) + " without interrupting anything: book it after its current task";
  }
}

void BookingService::adopt(const scheduling::Solution& solution, const std::string& why) {
  Planner::applyTo(solution.schedule, [&](TaskId id) {
    auto it = open_.find(id);
    return it == open_.end() ? nullptr : &it->second.task;
  });
  schedule_ = solution.schedule;
  last_solver_ = solution.solver;
  dirty_since_improve_ = true;
  log::debug("plan adopted after {}: objective {:.1f} by {}", why, solution.objective, solution.solver);
}

void BookingService::savePlan(TimeMs now) {
  const TimeMs tolerance = options_.plan_tolerance;
  std::vector<OpenTask*> moved;
  for (auto& [id, o] : open_) {
    const SavedPlan& saved = o.saved;
    if (saved.status != o.task.status || saved.robot != o.task.robot ||
        plannedTimeMoved(saved.planned_start, o.task.planned_start, tolerance) ||
        plannedTimeMoved(saved.planned_end, o.task.planned_end, tolerance))
      moved.push_back(&o);
  }
  if (moved.empty()) return;
  store_.transaction([&] {
    for (const OpenTask* o : moved) store_.updatePlan(o->task, now);
  });
  for (OpenTask* o : moved) o->saved = planOf(o->task);
}

void BookingService::replan(TimeMs now, const std::string& why, bool exact) {
  // Tasks that no longer fit are failed one at a time, the offending one first, until the rest fit.
  for (int attempt = 0; attempt < 50; ++attempt) {
    PlanningProblem built = build(now);
    for (const auto& [id, reason] : built.unplannable) failTask(id, reason, now, true);
    if (!built.unplannable.empty()) continue;
    if (built.problem.tasks.empty()) {
      schedule_ = {};
      for (const auto& r : built.problem.robots) schedule_.robots.push_back({r.id, {}});
      return;
    }
    if (built.problem.robots.empty()) {
      for (const auto& [id, o] : std::map<TaskId, OpenTask>(open_))
        if (o.task.status != TaskStatus::Active) failTask(id, "no robot is available", now, true);
      return;
    }
    scheduling::SolveOptions solve_options;
    solve_options.solver = exact ? scheduling::SolverKind::Auto : scheduling::SolverKind::Heuristic;
    solve_options.budget = exact ? options_.replan_budget : options_.booking_budget;
    solve_options.offer_budget = std::chrono::milliseconds::zero();  // a failed task is not re-booked here
    solve_options.previous = schedule_;
    auto result = scheduling::solve(built.problem, solve_options);
    if (auto* solution = std::get_if<scheduling::Solution>(&result)) {
      adopt(*solution, why);
      savePlan(now);
      return;
    }
    if (auto* invalid = std::get_if<scheduling::Invalid>(&result)) {
      log::error("re-plan after {}: scheduler rejected its problem: {}", why, invalid->message());
      return;
    }
    const auto& infeasible = std::get<scheduling::Infeasible>(result);
    // The first task the scheduler names that may still be given up (not one a robot runs): the
    // one that does not fit, else one in its way; the latest-ending one only when it names none.
    TaskId victim = 0;
    for (TaskId id : infeasible.tasks)
      if (open_.count(id) && open_.at(id).task.status != TaskStatus::Active) {
        victim = id;
        break;
      }
    if (!victim) {
      for (const auto& [id, o] : open_)
        if (o.task.status != TaskStatus::Active && (!victim || o.task.window_end > open_.at(victim).task.window_end))
          victim = id;
      if (!victim) return;
    }
    failTask(victim, "no longer fits the schedule after " + why + ": " + infeasible.reason, now, true);
  }
}

void BookingService::failTask(TaskId id, const std::string& reason, TimeMs now, bool infeasible) {
  auto stored = store_.getTask(id);
  if (!stored || isTerminal(stored->task.status)) {
    removeOpen(id);
    return;
  }
  endTask(*stored, TaskStatus::Failed, now, now, "failed", stored->task.robot, reason, [&](const Task& t) {
    return infeasible ? notify::infeasibleNotice(t, reason, now) : notify::failedNotice(t, reason, now);
  });
  log::warn("task {} failed: {}", id, reason);
}

void BookingService::endTask(store::StoredTask& stored, TaskStatus status, TimeMs at, TimeMs now,
                             const std::string& event, const std::string& robot, const std::string& detail,
                             const std::function<std::optional<store::NewNotice>(const Task&)>& notice,
                             const std::function<void()>& also) {
  store_.transaction([&] {
    stored.task.status = status;
    stored.actual_end = at;
    store_.updateTask(stored, now);
    store_.appendEvent(stored.task.id, at, event, robot, detail);
    if (notice)
      if (auto n = notice(stored.task)) store_.enqueueNotice(*n, now);
    if (also) also();
  });
  removeOpen(stored.task.id);
}

void BookingService::removeOpen(TaskId id) {
  open_.erase(id);
  for (auto& plan : schedule_.robots)
    plan.tasks.erase(std::remove_if(plan.tasks.begin(), plan.tasks.end(), [&](const auto& t) { return t.id == id; }),
                     plan.tasks.end());
  dirty_since_improve_ = true;
}

CancelReply BookingService::cancel(const CancelRequest& request, TimeMs now, const CancelAuthorizer& authorize) {
  if (auto repeat = recall<CancelReply>(store_, request)) return *repeat;
  CancelReply reply;
  reply.client_id = request.client_id;
  reply.request_id = request.request_id;
  auto done = [&](ReplyStatus status, std::string reason) {
    reply.status = status;
    reply.reason = std::move(reason);
    remember(store_, request, reply, now);
    return reply;
  };

  TaskId id = request.task_id;
  if (id == 0) {
    auto current = currentTaskOf(request.robot);
    if (!current) return done(ReplyStatus::NotFound, "robot '" + request.robot + "' has no current task");
    id = *current;
  }
  auto stored = store_.getTask(id);
  if (!stored) return done(ReplyStatus::NotFound, "no task " + std::to_string(id));
  reply.task_id = id;
  reply.owner_name = stored->task.owner_name;
  if (isTerminal(stored->task.status))
    return done(ReplyStatus::Invalid,
                "task " + std::to_string(id) + " is already " + std::string(toString(stored->task.status)));
  const CancelVerdict verdict = authorize(stored->task);
  if (!verdict.allowed) {
    log::warn("refused: {} asked to cancel task {} of '{}': {}", verdict.by, id, stored->task.owner_name,
              verdict.reason);
    store_.appendEvent(id, now, "cancel-refused", stored->task.robot, "asked by " + verdict.by);
    reply.field = verdict.field;
    return done(ReplyStatus::Unauthorized, verdict.reason);
  }
  endTask(
      *stored, TaskStatus::Cancelled, now, now, "cancelled", stored->task.robot, "by " + verdict.by,
      [&](const Task& t) { return notify::cancelNotice(t, verdict.by, now); },
      [&] {
        reply.status = ReplyStatus::Success;
        remember(store_, request, reply, now);
      });
  log::info("task {} cancelled by {}", id, verdict.by);
  replan(now, "cancel of task " + std::to_string(id), false);
  return reply;
}

QueryReply BookingService::query(const QueryRequest& request, TimeMs now) const {
  QueryReply reply;
  reply.client_id = request.client_id;
  reply.request_id = request.request_id;
  reply.server_name = options_.server_name;
  reply.server_time = now;
  reply.status = ReplyStatus::Success;
  for (const auto& [id, robot] : fleet_.robots()) reply.robots.push_back(id);
  if (request.kind == QueryKind::Tasks) {
    store::TaskFilter filter;
    if (!request.robot_filter.empty()) filter.robot = request.robot_filter;
    if (!request.status_filter.empty()) {
      auto status = parseTaskStatus(request.status_filter);
      if (!status) {
        reply.status = ReplyStatus::Invalid;
        reply.reason = "unknown status '" + request.status_filter + "'";
        return reply;
      }
      filter.statuses = {*status};
    }
    const auto tasks = store_.listTasks(filter);
    const std::size_t first = tasks.size() > options_.max_query_tasks ? tasks.size() - options_.max_query_tasks : 0;
    for (std::size_t i = first; i < tasks.size(); ++i) reply.tasks.push_back(tasks[i].task);
    if (first > 0)
      reply.reason =
          "the newest " + std::to_string(reply.tasks.size()) + " of " + std::to_string(tasks.size()) + " tasks";
  } else if (request.kind == QueryKind::Users) {
    for (const auto& u : store_.listUsers())
      reply.users.push_back({u.name, u.email, u.role == store::UserRole::Administrator});
  }
  return reply;
}

void BookingService::onStatus(const RobotStatus& status, TimeMs now) {
  if (status.robot.empty()) return;
  const auto arrival = fleet_.onStatus(status, now);
  if (arrival != FleetTracker::Arrival::Known) {
    publisher_.resend(status.robot);
    replan(now, "robot " + status.robot + (arrival == FleetTracker::Arrival::Joined ? " joined" : " returned"), false);
  }
  // A started task the event for which was missed still becomes active, but only once the robot
  // acts on its latest schedule: before that it may still report a task the schedule preempted.
  const bool up_to_date = status.schedule_revision >= publisher_.revision(status.robot);
  if (up_to_date && status.current_task && open_.count(status.current_task) &&
      open_.at(status.current_task).task.status != TaskStatus::Active &&
      open_.at(status.current_task).task.robot == status.robot) {
    onEvent({status.robot, status.current_task, TaskEventKind::Started, 0, status.current_action, "from status", now},
            now);
  }
  // Running late against the plan: re-plan (at most every late_threshold).
  if (status.current_task && open_.count(status.current_task) && status.eta > 0) {
    const Task& t = open_.at(status.current_task).task;
    if (status.eta > t.planned_end + options_.late_threshold && now - last_late_replan_ > options_.late_threshold) {
      last_late_replan_ = now;
      log::info("robot {} runs late on task {} (eta {}, planned end {}): re-planning", status.robot, t.id,
                formatIso8601(status.eta), formatIso8601(t.planned_end));
      replan(now, "robot " + status.robot + " running late", false);
    }
  }
}

bool BookingService::alreadyLogged(TaskId id, std::string_view kind, const std::string& robot, TimeMs at,
                                   const std::string& detail) const {
  for (const auto& e : store_.events(id))
    if (e.kind == kind && e.robot == robot && e.time == at && e.detail == detail) return true;
  return false;
}

void BookingService::onEvent(const TaskEvent& event, TimeMs now) {
  std::uint64_t held = 0;
  auto stored = store_.getTask(event.task_id);
  if (!stored) {
    if (refusals_.admit("event-unknown-task", held))
      log::warn("event '{}' from {} for unknown task {} ignored{}", toString(event.kind), event.robot, event.task_id,
                log::heldBack(held));
    return;
  }
  // A late or repeated event changes a finished task no more (a restarted server hears the
  // robots' recent events again: their writers keep them, deploy/dds/profiles.xml "events").
  if (isTerminal(stored->task.status)) return;
  Task& t = stored->task;
  // Only the robot a task is planned on (or runs on) reports on it.
  const auto open = open_.find(t.id);
  const std::string& assigned = open != open_.end() ? open->second.task.robot : t.robot;
  if (event.robot.empty() || event.robot != assigned) {
    ++refused_events_;
    if (refusals_.admit("event-not-assigned", held)) {
      const std::string detail = std::string(toString(event.kind)) + " of task " + std::to_string(t.id) +
                                 " claimed by '" + event.robot + "', which is assigned to '" + assigned + "'" +
                                 log::heldBack(held);
      if (forgery_report_)
        forgery_report_(event.robot, "task event", detail, now);
      else
        log::warn("refused a task event: {}", detail);
    }
    return;
  }
  const std::string detail =
      event.action.empty() ? event.detail : event.action + (event.detail.empty() ? "" : ": " + event.detail);
  // A robot's event is logged at the robot's time: the same event heard again is found by it.
  const TimeMs at = isSaneTime(event.stamp) ? event.stamp : now;
  const auto repeated = [&](std::string_view kind, const std::string& logged_detail) {
    return at == event.stamp && alreadyLogged(t.id, kind, event.robot, at, logged_detail);
  };
  switch (event.kind) {
    case TaskEventKind::ActionProgress:
      if (repeated("progress", detail)) return;
      store_.appendEvent(t.id, at, "progress", event.robot, detail);
      return;
    case TaskEventKind::Started:
      if (t.status == TaskStatus::Active || repeated("started", detail)) return;
      store_.transaction([&] {
        t.status = TaskStatus::Active;
        t.robot = event.robot;
        if (!stored->actual_start) stored->actual_start = at;
        store_.updateTask(*stored, now);
        store_.setPin(t.id, pinText(Pin::Robot), event.robot, now);
        store_.appendEvent(t.id, at, "started", event.robot, detail);
      });
      if (open_.count(t.id)) {
        open_[t.id].task = t;
        open_[t.id].saved = planOf(t);
        open_[t.id].pin = Pin::Robot;
        open_[t.id].pin_robot = event.robot;
      }
      return;
    case TaskEventKind::Preempted:
      // Only a running task is preempted; a repeat (or a replay) of an old preemption is not.
      if (t.status != TaskStatus::Active || repeated("preempted", pinDetail(Pin::Robot, event.robot))) return;
      store_.transaction([&] {
        t.status = TaskStatus::Scheduled;
        store_.updateTask(*stored, now);
        store_.setPin(t.id, pinText(Pin::Robot), event.robot, now);
        store_.appendEvent(t.id, at, "preempted", event.robot, pinDetail(Pin::Robot, event.robot));
      });
      if (open_.count(t.id)) {
        open_[t.id].task.status = TaskStatus::Scheduled;
        open_[t.id].saved = planOf(t);
        open_[t.id].pin = Pin::Robot;
        open_[t.id].pin_robot = event.robot;
      }
      return;
    case TaskEventKind::Completed:
    case TaskEventKind::Cancelled:
      if (!stored->actual_start) stored->actual_start = at;  // its start event never came
      endTask(*stored, event.kind == TaskEventKind::Completed ? TaskStatus::Completed : TaskStatus::Cancelled, at, now,
              std::string(toString(event.kind)), event.robot, detail, {});
      log::info("task {} {} by {}", t.id, toString(event.kind), event.robot);
      replan(now, "task " + std::to_string(t.id) + " " + std::string(toString(event.kind)), false);
      return;
    case TaskEventKind::Failed:
      failTask(t.id, "failed on " + event.robot + ": " + detail, now, false);
      replan(now, "failure of task " + std::to_string(t.id), false);
      return;
  }
}

void BookingService::onRobotLost(const std::string& robot, TimeMs now) { fleet_.onLost(robot, now); }

void BookingService::tick(TimeMs now) {
  for (const auto& robot : fleet_.takeGivenUp(now)) giveUpRobot(robot, now);
}

void BookingService::giveUpRobot(const std::string& robot, TimeMs now) {
  const bool carrying = !fleet_.find(robot)->carrying.empty();
  log::warn("robot {} is gone: re-planning its tasks", robot);
  for (auto& [id, o] : std::map<TaskId, OpenTask>(open_)) {
    if (o.task.robot != robot && o.pin_robot != robot) continue;
    if (o.task.status == TaskStatus::Active && carrying) {
      failTask(id, "robot " + robot + " went away while carrying its object", now, false);
      continue;
    }
    auto& entry = open_.at(id);
    entry.task.status = TaskStatus::Scheduled;
    entry.pin = Pin::None;
    entry.pin_robot.clear();
    store_.transaction([&] {
      store_.setPin(id, pinText(Pin::None), "", now);
      store_.appendEvent(id, now, "unpinned", robot, "pin=none robot " + robot + " lost");
    });
  }
  replan(now, "loss of robot " + robot, false);
}

bool BookingService::improve(TimeMs now, const std::atomic<bool>* stop) {
  dirty_since_improve_ = false;
  PlanningProblem built = build(now);
  if (built.problem.tasks.empty() || built.problem.robots.empty() || !built.unplannable.empty()) return false;
  scheduling::SolveOptions solve_options;
  solve_options.budget = options_.replan_budget;
  solve_options.offer_budget = std::chrono::milliseconds::zero();  // only a solution is of use
  solve_options.previous = schedule_;
  solve_options.stop = stop;
  auto result = scheduling::solve(built.problem, solve_options);
  auto* solution = std::get_if<scheduling::Solution>(&result);
  if (!solution) return false;
  // Keep the current plan unless the new one is strictly better.
  const auto current_violations = scheduling::checkSchedule(built.problem, schedule_);
  if (current_violations.empty() && scheduling::objectiveOf(built.problem, schedule_) <= solution->objective + 1e-6) {
    dirty_since_improve_ = false;
    return false;
  }
  adopt(*solution, "improvement");
  savePlan(now);
  dirty_since_improve_ = false;
  return true;
}

std::vector<RobotSchedule> BookingService::takeChangedSchedules(TimeMs now) {
  std::vector<Task> tasks;
  for (const auto& [id, o] : open_) tasks.push_back(o.task);
  std::vector<std::string> robots;
  for (const auto& [id, r] : fleet_.robots()) robots.push_back(id);
  return publisher_.takeChanged(robots, Planner::perRobot(schedule_, tasks), now);
}

}  // namespace cobot::server
