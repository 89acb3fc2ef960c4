// The exact single-robot engine: dynamic programming over the subsets of tasks done so far.
// A state is (the set done, the task done last); its labels are (time the robot is free,
// cost so far), and a label that is both later and dearer than another of the same state is
// dropped, since the cost to come never falls as the robot becomes free later (every start is
// as early as the windows allow, and all weights are non-negative). Labels whose cost plus a
// lower bound on the tasks left reaches the incumbent are cut, and so are those that leave a
// task no way to meet its window. Loads depend only on the set done, a delivery needs its
// pickup in the set, a `first` task can only open the route: the same rules as
// RouteEvaluator, whose cost of the returned route is the optimum.
#include "server/scheduling/internal.h"

#include <algorithm>
#include <bit>
#include <limits>
#include <unordered_map>

namespace cobot::scheduling::detail {
namespace {

struct Label {
  TimeMs free_at = 0;
  double cost = 0.0;
  std::uint32_t parent = 0;  // index of the label it extends in the previous layer's store
};

class SubsetProgram {
 public:
  SubsetProgram(const RouteEvaluator& ev, const Deadline& deadline, std::size_t max_labels)
      : ev_(ev), p_(ev.problem()), deadline_(deadline), max_labels_(max_labels), n_(p_.tasks.size()) {
    const Objective& o = p_.objective;
    min_in_.assign(n_, kNoPath);
    for (std::size_t k = 0; k < n_; ++k) {
      TimeMs best = ev_.travel(p_.robots[0].location, p_.tasks[k].entry);
      for (std::size_t i = 0; i < n_; ++i)
        if (i != k) best = std::min(best, ev_.travel(p_.tasks[i].exit, p_.tasks[k].entry));
      min_in_[k] = best;
    }
    delay_w_ = o.delay;
    travel_w_ = o.travel;
    for (std::size_t k = 0; k < n_; ++k) {
      if (p_.tasks[k].first) first_ = first_ ? kTwoFirsts : k;
      if (const auto other = ev_.partner(k); other && !ev_.isPickup(k)) pickup_of_[k] = *other;
    }
  }

  // See solveSingleRobot().
  std::optional<std::optional<Route>> run(double incumbent) {
    if (first_ == kTwoFirsts) return std::optional<Route>{};
    for (std::size_t k = 0; k < n_; ++k)
      if (!ev_.allowed(k, 0)) return std::optional<Route>{};
    incumbent_ = incumbent;
    if (n_ == 0) return std::optional<Route>{Route{}};

    layers_.assign(n_ + 1, {});
    // Layer 1: every task that can open the route.
    const TimeMs t0 = ev_.freeAt(0);
    for (std::size_t k = 0; k < n_; ++k) {
      if (first_ && *first_ != k) continue;
      extend(layers_[1], 0, kNone, t0, 0.0, 0, k, 0);
    }
    for (std::size_t size = 1; size < n_; ++size) {
      if (deadline_.expired() || labels_ > max_labels_) return std::nullopt;
      const Layer& from = layers_[size];
      Layer& to = layers_[size + 1];
      for (std::uint32_t i = 0; i < from.labels.size(); ++i) {
        const Entry& e = from.labels[i];
        if (e.label.cost == kInfeasibleCost) continue;  // dominated after it was stored
        for (std::size_t k = 0; k < n_; ++k) {
          if (e.mask & bit(k)) continue;
          extend(to, e.mask, e.last, e.label.free_at, e.label.cost, e.mask, k, i);
        }
        if ((i & 1023u) == 0 && (deadline_.expired() || labels_ > max_labels_)) return std::nullopt;
      }
      to.states = {};  // dominance is within a layer: only the labels stay, for the way back
    }
    return best();
  }

 private:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  static constexpr std::size_t kTwoFirsts = kNone - 1;
  struct Entry {
    std::uint32_t mask;
    std::size_t last;
    Label label;
  };
  struct Layer {
    std::vector<Entry> labels;
    // (mask, last) -> indices into labels of its non-dominated labels
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> states;
  };

  static std::uint32_t bit(std::size_t k) { return std::uint32_t{1} << k; }

  // Appends task k after `last` (kNone: the robot's location) to a label of set `mask`.
  void extend(Layer& to, std::uint32_t mask, std::size_t last, TimeMs free_at, double cost, std::uint32_t done,
              std::size_t k, std::uint32_t parent) {
    const Task& task = p_.tasks[k];
    if (task.first && done != 0) return;
    if (const auto it = pickup_of_.find(k); it != pickup_of_.end() && !(done & bit(it->second))) return;
    const std::uint32_t next = mask | bit(k);
    if (const auto& cap = p_.robots[0].capacity) {
      std::int64_t load = 0;
      for (std::size_t i = 0; i < n_; ++i)
        if (next & bit(i)) load += p_.tasks[i].demand;
      // Every prefix of the route is a subset on the way here, checked when it was reached.
      if (load < 0 || load > *cap) return;
    }
    const Location here = last == kNone ? p_.robots[0].location : p_.tasks[last].exit;
    const TimeMs leg = ev_.travel(here, task.entry);
    if (leg == kNoPath) return;
    const TimeMs start = std::max(free_at + leg, task.window_start);
    if (start + task.duration > task.window_end) return;
    Label label{start + task.duration,
                cost + delay_w_ * task.priority * static_cast<double>(start - task.window_start) +
                    travel_w_ * static_cast<double>(leg),
                parent};
    if (!promising(next, label)) return;
    const std::uint64_t key = (std::uint64_t{next} << 6) | k;
    auto& indices = to.states[key];
    for (std::uint32_t j : indices) {
      const Label& other = to.labels[j].label;
      if (other.free_at <= label.free_at && other.cost <= label.cost) return;  // dominated
    }
    // Drop the labels the new one dominates (marking them unreachable keeps indices valid).
    std::erase_if(indices, [&](std::uint32_t j) {
      Label& other = to.labels[j].label;
      if (label.free_at <= other.free_at && label.cost <= other.cost) {
        other.cost = kInfeasibleCost;
        return true;
      }
      return false;
    });
    indices.push_back(static_cast<std::uint32_t>(to.labels.size()));
    to.labels.push_back({next, k, label});
    ++labels_;
  }

  // False when the label cannot lead below the incumbent or cannot meet a window left.
  bool promising(std::uint32_t mask, const Label& label) const {
    double bound = label.cost + p_.objective.vehicle;
    for (std::size_t k = 0; k < n_; ++k) {
      if (mask & bit(k)) continue;
      const Task& task = p_.tasks[k];
      if (min_in_[k] == kNoPath) return false;
      const TimeMs earliest = std::max(label.free_at + min_in_[k], task.window_start);
      if (earliest + task.duration > task.window_end) return false;
      bound += delay_w_ * task.priority * static_cast<double>(earliest - task.window_start) +
               travel_w_ * static_cast<double>(min_in_[k]);
    }
    return bound < beatable();
  }

  // A cost below this beats the incumbent (by more than rounding).
  double beatable() const {
    return incumbent_ == kInfeasibleCost ? kInfeasibleCost : incumbent_ - 1e-9 * std::max(1.0, std::abs(incumbent_));
  }

  // The cheapest complete route, if it beats the incumbent (the way back to an end location
  // comes only now, after the cuts).
  std::optional<Route> best() const {
    const Layer& full = layers_[n_];
    const Robot& robot = p_.robots[0];
    double best_cost = beatable();
    std::optional<std::uint32_t> best_index;
    for (std::uint32_t i = 0; i < full.labels.size(); ++i) {
      const Entry& e = full.labels[i];
      if (e.label.cost == kInfeasibleCost) continue;
      double cost = e.label.cost + p_.objective.vehicle;
      if (robot.end_location) {
        const TimeMs leg = ev_.travel(p_.tasks[e.last].exit, *robot.end_location);
        if (leg == kNoPath || e.label.free_at + leg > robot.end_by) continue;
        cost += travel_w_ * static_cast<double>(leg);
      }
      if (cost < best_cost) {
        best_cost = cost;
        best_index = i;
      }
    }
    if (!best_index) return std::nullopt;
    Route route(n_);
    std::uint32_t index = *best_index;
    for (std::size_t size = n_; size >= 1; --size) {
      const Entry& e = layers_[size].labels[index];
      route[size - 1] = e.last;
      index = e.label.parent;
    }
    return route;
  }

  const RouteEvaluator& ev_;
  const Problem& p_;
  Deadline deadline_;
  std::size_t max_labels_;
  std::size_t n_;
  std::vector<TimeMs> min_in_;  // least travel into each task from anywhere it can follow
  std::optional<std::size_t> first_;
  std::unordered_map<std::size_t, std::size_t> pickup_of_;  // delivery -> its pickup
  double delay_w_ = 0.0, travel_w_ = 0.0;
  double incumbent_ = kInfeasibleCost;
  std::vector<Layer> layers_;
  std::size_t labels_ = 0;
};

}  // namespace

std::optional<std::optional<Route>> solveSingleRobot(const RouteEvaluator& evaluator, double incumbent,
                                                     const Deadline& deadline, std::size_t max_labels) {
  if (evaluator.robotCount() != 1 || evaluator.taskCount() > kSingleRobotMaxTasks) return std::nullopt;
  return SubsetProgram(evaluator, deadline, max_labels).run(incumbent);
}

}  // namespace cobot::scheduling::detail
