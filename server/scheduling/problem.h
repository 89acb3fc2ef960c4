// The scheduler core's own problem and result types: robots, tasks reduced to blocks
// (entry place, exit place, service duration, time window), a travel-time matrix between
// location indices, optional loads (per-task demand, per-robot capacity) and pickup-and-delivery
// pairs, a pluggable objective, and what a solve returns (a schedule, "infeasible"
// with the conflict and a later start that would fit, or "invalid" naming the field).
// No middleware, no clock: the caller passes `now`.
#pragma once

#include "common/time.h"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace cobot::scheduling {

using TaskId = std::int64_t;
using Location = std::size_t;  // index into the travel matrix

// A travel matrix entry meaning "no path".
inline constexpr TimeMs kNoPath = std::numeric_limits<TimeMs>::max();

// travel[from][to] in ms; may be asymmetric. Square, zero diagonal expected.
struct TravelMatrix {
  std::vector<std::vector<TimeMs>> ms;
  std::size_t size() const { return ms.size(); }
  TimeMs operator()(Location from, Location to) const { return ms[from][to]; }
  bool reachable(Location from, Location to) const { return ms[from][to] != kNoPath; }
  bool operator==(const TravelMatrix&) const = default;
};

struct Robot {
  std::string id;
  Location location = 0;    // where the robot is (or will be) when it becomes free
  TimeMs available_at = 0;  // earlier than `now` means `now`
  // Optional depot the route must return to (Solomon / Li & Lim style), by `end_by`.
  std::optional<Location> end_location;
  TimeMs end_by = std::numeric_limits<TimeMs>::max();
  // Optional load limit: along the route the load (the sum of the demands done so far,
  // starting empty) stays within [0, capacity]. Without it loads are not checked.
  std::optional<std::int64_t> capacity;
  bool operator==(const Robot&) const = default;
};

// One task as the caller reduced it to a block: the robot reaches `entry`, spends `duration`
// there and on its way inside the block (e.g. pickup -> dropoff), and leaves from `exit`.
struct Task {
  TaskId id = 0;
  Location entry = 0;
  Location exit = 0;
  TimeMs duration = 0;
  TimeMs window_start = 0;           // planned start >= window_start
  TimeMs window_end = 0;             // planned start + duration <= window_end
  double priority = 1.0;             // weight of this task's start delay
  std::optional<std::string> robot;  // pinned to this robot id
  // Must be the first task of its (pinned) robot: a NEW_TASK_NOW booking, a delivery whose
  // object the robot already carries, a task already started.
  bool first = false;
  // For a MultiObjectDeliver: the order of its stops the block was built with (reported only).
  std::vector<std::size_t> stop_order;
  // Load change when the task is done: > 0 picks up (a Solomon customer's demand, a Li & Lim
  // pickup), < 0 delivers. Checked against Robot::capacity.
  std::int64_t demand = 0;
  // What an Infeasible's reasons call this task ("this task", for a booking's task that has no
  // id yet); empty: "task <id>".
  std::string name;
  bool operator==(const Task&) const = default;
};

// What is minimized, as weights of three terms, so that other objectives plug in:
//   delay   * sum_i priority_i * (start_i - window_start_i)
// + travel  * total travel time between blocks (and back to a robot's end location)
// + vehicle * number of robots used.
// CoBot (the paper's, plus a tie-breaker): {1, 0.001, 0}. Solomon / Li & Lim ("vehicles
// first, then distance", distances as the matrix): {0, 1, big}.
struct Objective {
  double delay = 1.0;
  double travel = 0.001;
  double vehicle = 0.0;
  static Objective cobot() { return {}; }
  static Objective vehiclesThenDistance(double vehicle_weight = 1e7) { return {0.0, 1.0, vehicle_weight}; }
  bool operator==(const Objective&) const = default;
};

// A pickup and its delivery: the same robot does both, the pickup first; other tasks may come
// in between (Li & Lim PDPTW). A task belongs to at most one pair.
struct PickupDelivery {
  TaskId pickup = 0;
  TaskId delivery = 0;
  bool operator==(const PickupDelivery&) const = default;
};

struct Problem {
  TimeMs now = 0;
  TravelMatrix travel;
  std::vector<Robot> robots;
  std::vector<Task> tasks;
  std::vector<PickupDelivery> pairs;
  Objective objective;
  // The booking being tried, if any: an infeasible answer names it and suggests when it fits.
  std::optional<TaskId> new_task;
  bool operator==(const Problem&) const = default;
};

struct PlannedTask {
  TaskId id = 0;
  TimeMs start = 0;
  TimeMs end = 0;
  bool operator==(const PlannedTask&) const = default;
};

struct RobotPlan {
  std::string robot;
  std::vector<PlannedTask> tasks;  // in execution order
  bool operator==(const RobotPlan&) const = default;
};

// One plan per robot, in the order of Problem::robots.
struct Schedule {
  std::vector<RobotPlan> robots;
  bool operator==(const Schedule&) const = default;
};

struct Solution {
  Schedule schedule;
  double objective = 0.0;
  std::string solver;  // "heuristic", "mip", "insertion", "brute-force", ...
  bool proven_optimal = false;
  std::optional<double> gap;  // relative gap to the solver's bound, where it has one
  double elapsed_ms = 0.0;
};

struct Infeasible {
  std::string reason;         // names the window or the tasks that conflict
  std::vector<TaskId> tasks;  // the ids involved, the offending task first
  // A later window start (same window length) at which the offending task (Problem::new_task
  // if set) fits beside the others: the first start on the candidate grid (offerCandidates())
  // at which a feasibility check of the problem, with that window moved there, found a
  // schedule. Feasibility need not be monotone in the start: a start between two candidates,
  // or past a candidate that fits, may not fit.
  std::optional<TimeMs> earliest_start;
  // earliest_start is the earliest candidate that fits: the refusal itself and every earlier
  // candidate were proven infeasible (exact checks). False: the earliest found.
  bool earliest_proven = false;
  // Why no earliest_start is offered, when a search ran ("no start on the candidate grid up to
  // ... fits", its budget ran out, the other tasks do not fit together either).
  std::string no_offer;
  bool proven = false;  // false: no schedule found within the budget
  std::string solver;
  double elapsed_ms = 0.0;
};

struct Invalid {
  std::string field;   // "tasks[3].robot"
  std::string reason;  // "unknown robot 'cobot9'"
  std::string message() const { return field + ": " + reason; }
};

using SolveResult = std::variant<Solution, Infeasible, Invalid>;

// Structural checks (indices in range, square matrix, unique ids, known pinned robots,
// `first` only with a pin and at most one per robot, non-negative durations, priorities,
// non-negative capacities, pairs of two distinct known tasks with each task in one pair at most).
std::optional<Invalid> validateProblem(const Problem& problem);

// Index of the task with this id, if any.
std::optional<std::size_t> findTask(const Problem& problem, TaskId id);

}  // namespace cobot::scheduling
