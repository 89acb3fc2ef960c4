#include "server/scheduling/internal.h"

#include <stdexcept>

namespace cobot::scheduling::detail {
namespace {

// Builds robot 0's route task by task, closes it, goes on with robot 1, and so on: every
// (assignment, order) is visited exactly once. An infeasible prefix is cut off, since
// appending never moves earlier tasks nor repairs a load or a delivery before its pickup (a
// robot with an end location is only checked when its route is closed: a detour can be
// quicker than the direct way back on a non-metric matrix).
class Exhaustive {
 public:
  Exhaustive(const RouteEvaluator& ev, bool any, const Deadline* deadline)
      : ev_(ev), any_(any), deadline_(deadline), routes_(ev.robotCount()), used_(ev.taskCount(), false) {}

  ExhaustiveOutcome run() {
    recurse(0, 0, 0.0);
    return {best_, !gave_up_};
  }

 private:
  // Whether to stop: a schedule found that is enough, or the deadline passed (looked at on the
  // first step and every 1024th after).
  bool done() {
    if (any_ && best_) return true;
    if (!gave_up_ && deadline_ && (steps_++ & 1023u) == 0 && deadline_->expired()) gave_up_ = true;
    return gave_up_;
  }

  void recurse(std::size_t robot, std::size_t placed, double closed_cost) {
    if (done()) return;
    const bool last_robot = robot + 1 == routes_.size();
    if (placed == ev_.taskCount() || last_robot) {
      // Remaining tasks must go to this robot (or none remain): only a complete route counts.
      if (placed == ev_.taskCount()) {
        double cost = closed_cost;
        for (std::size_t r = robot; r < routes_.size(); ++r) cost += ev_.cost(r, routes_[r]);
        if (cost < best_cost_) {
          best_cost_ = cost;
          best_ = routes_;
        }
        return;
      }
    } else {
      const double cost = ev_.cost(robot, routes_[robot]);
      if (cost != kInfeasibleCost) recurse(robot + 1, placed, closed_cost + cost);
    }
    const bool prune = !ev_.problem().robots[robot].end_location;
    for (std::size_t task = 0; task < ev_.taskCount(); ++task) {
      if (used_[task]) continue;
      used_[task] = true;
      routes_[robot].push_back(task);
      if (!prune || ev_.feasiblePrefix(robot, routes_[robot])) recurse(robot, placed + 1, closed_cost);
      routes_[robot].pop_back();
      used_[task] = false;
    }
  }

  const RouteEvaluator& ev_;
  bool any_;
  const Deadline* deadline_;
  std::size_t steps_ = 0;
  bool gave_up_ = false;
  Routes routes_;
  std::vector<bool> used_;
  std::optional<Routes> best_;
  double best_cost_ = kInfeasibleCost;
};

}  // namespace

ExhaustiveOutcome exhaustive(const RouteEvaluator& evaluator, bool any, const Deadline* deadline) {
  if (evaluator.taskCount() > kBruteForceMaxTasks) {
    throw std::invalid_argument("brute force is for at most " + std::to_string(kBruteForceMaxTasks) + " tasks");
  }
  return Exhaustive(evaluator, any, deadline).run();
}

std::optional<Routes> bruteForce(const RouteEvaluator& evaluator) {
  return exhaustive(evaluator, false, nullptr).routes;
}

}  // namespace cobot::scheduling::detail
