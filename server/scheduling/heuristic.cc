#include "server/scheduling/internal.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace cobot::scheduling::detail {
namespace {

constexpr double kEpsilon = 1e-9;

struct Insertion {
  std::size_t robot = 0;
  std::size_t pos = 0;
  double delta = kInfeasibleCost;
};

Insertion bestInsertion(const RouteEvaluator& ev, const Routes& routes, const std::vector<double>& costs,
                        std::size_t task) {
  Insertion best;
  const bool first = ev.problem().tasks[task].first;
  for (std::size_t r = 0; r < routes.size(); ++r) {
    if (!ev.allowed(task, r)) continue;
    const std::size_t last = first ? 0 : routes[r].size();
    for (std::size_t pos = 0; pos <= last; ++pos) {
      const double c = ev.costWithInsert(r, routes[r], pos, task);
      if (c == kInfeasibleCost) continue;
      if (c - costs[r] < best.delta) best = {r, pos, c - costs[r]};
    }
  }
  return best;
}

// The state the search moves through: routes with their cached costs, and what is left out.
// Placing every task comes before cost.
struct State {
  Routes routes;
  std::vector<double> costs;
  std::vector<std::size_t> unassigned;
  double cost = 0.0;

  bool betterThan(const State& other) const {
    if (unassigned.size() != other.unassigned.size()) return unassigned.size() < other.unassigned.size();
    return cost < other.cost - kEpsilon * std::max(1.0, std::abs(other.cost));
  }
};

class Search {
 public:
  Search(const RouteEvaluator& ev, const SolveOptions& options, const Deadline& deadline)
      : ev_(ev), options_(options), deadline_(deadline), rng_(options.seed) {}

  State construct(const Routes* start) {
    State s;
    s.routes.assign(ev_.robotCount(), {});
    s.costs.assign(ev_.robotCount(), 0.0);
    std::vector<bool> placed(ev_.taskCount(), false);
    if (start) {
      // Keep each route's tasks in their order as long as they still fit.
      for (std::size_t r = 0; r < start->size() && r < s.routes.size(); ++r) {
        for (std::size_t task : (*start)[r]) {
          s.routes[r].push_back(task);
          if (ev_.cost(r, s.routes[r]) == kInfeasibleCost) {
            s.routes[r].pop_back();
          } else {
            placed[task] = true;
          }
        }
      }
    }
    for (std::size_t r = 0; r < s.routes.size(); ++r) s.costs[r] = ev_.cost(r, s.routes[r]);
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < ev_.taskCount(); ++i) {
      if (!placed[i]) todo.push_back(i);
    }
    // First tasks claim the front of their robot, then the tightest deadlines go first.
    const auto& tasks = ev_.problem().tasks;
    std::stable_sort(todo.begin(), todo.end(), [&](std::size_t a, std::size_t b) {
      if (tasks[a].first != tasks[b].first) return tasks[a].first;
      return tasks[a].window_end < tasks[b].window_end;
    });
    insertAll(s, todo);
    return s;
  }

  void insertAll(State& s, const std::vector<std::size_t>& tasks) {
    for (std::size_t task : tasks) {
      const Insertion at = bestInsertion(ev_, s.routes, s.costs, task);
      if (at.delta == kInfeasibleCost) {
        s.unassigned.push_back(task);
        continue;
      }
      Route& route = s.routes[at.robot];
      route.insert(route.begin() + static_cast<std::ptrdiff_t>(at.pos), task);
      s.costs[at.robot] += at.delta;
    }
    total(s);
  }

  // Moves one task to its best place anywhere, swaps pairs, reverses segments, until none
  // of these improves.
  void localSearch(State& s) {
    bool improved = true;
    while (improved && !deadline_.expired()) {
      improved = relocate(s) | swap(s) | twoOpt(s);
    }
    total(s);
  }

  State lns(State current) {
    State best = current;
    const std::size_t n = ev_.taskCount();
    if (n == 0) return best;
    const std::size_t idle_limit = 1000 + 20 * n;
    const std::size_t cap = options_.max_iterations.value_or(std::numeric_limits<std::size_t>::max());
    std::size_t idle = 0;
    for (std::size_t it = 0; it < cap && idle < idle_limit; ++it, ++idle) {
      if (deadline_.expired()) break;
      State candidate = current;
      std::vector<std::size_t> removed = ruin(candidate);
      removed.insert(removed.end(), candidate.unassigned.begin(), candidate.unassigned.end());
      candidate.unassigned.clear();
      orderForRecreate(removed);
      insertAll(candidate, removed);
      // Record-to-record acceptance: a slightly worse state may be taken to move on; the
      // threshold shrinks as the run proceeds.
      const double progress = cap == std::numeric_limits<std::size_t>::max()
                                  ? 0.0 : static_cast<double>(it) / static_cast<double>(cap);
      const double threshold = 0.01 * (1.0 - progress) * std::abs(best.cost);
      const bool accept = candidate.betterThan(current) ||
                          (candidate.unassigned.size() == best.unassigned.size() &&
                           candidate.cost < best.cost + threshold);
      if (candidate.betterThan(best)) {
        localSearch(candidate);
        best = candidate;
        idle = 0;
      }
      if (accept) current = std::move(candidate);
    }
    return best;
  }

 private:
  void total(State& s) const { s.cost = std::accumulate(s.costs.begin(), s.costs.end(), 0.0); }

  bool relocate(State& s) {
    bool any = false;
    for (std::size_t r = 0; r < s.routes.size(); ++r) {
      for (std::size_t p = 0; p < s.routes[r].size(); ++p) {
        const std::size_t task = s.routes[r][p];
        Route without = s.routes[r];
        without.erase(without.begin() + static_cast<std::ptrdiff_t>(p));
        const double removed_cost = ev_.cost(r, without);
        if (removed_cost == kInfeasibleCost) continue;
        std::swap(s.routes[r], without);
        const double saved = s.costs[r] - removed_cost;
        const double old_cost = s.costs[r];
        s.costs[r] = removed_cost;
        const Insertion at = bestInsertion(ev_, s.routes, s.costs, task);
        if (at.delta < saved - kEpsilon * std::max(1.0, std::abs(old_cost))) {
          Route& route = s.routes[at.robot];
          route.insert(route.begin() + static_cast<std::ptrdiff_t>(at.pos), task);
          s.costs[at.robot] += at.delta;
          any = true;
        } else {
          std::swap(s.routes[r], without);
          s.costs[r] = old_cost;
        }
      }
    }
    return any;
  }

  bool swap(State& s) {
    bool any = false;
    for (std::size_t r1 = 0; r1 < s.routes.size(); ++r1) {
      for (std::size_t r2 = r1; r2 < s.routes.size(); ++r2) {
        for (std::size_t p1 = 0; p1 < s.routes[r1].size(); ++p1) {
          for (std::size_t p2 = (r1 == r2 ? p1 + 1 : 0); p2 < s.routes[r2].size(); ++p2) {
            std::swap(s.routes[r1][p1], s.routes[r2][p2]);
            const double c1 = ev_.cost(r1, s.routes[r1]);
            const double c2 = r1 == r2 ? 0.0 : ev_.cost(r2, s.routes[r2]);
            const double before = s.costs[r1] + (r1 == r2 ? 0.0 : s.costs[r2]);
            if (c1 + c2 < before - kEpsilon * std::max(1.0, std::abs(before))) {
              s.costs[r1] = c1;
              if (r1 != r2) s.costs[r2] = c2;
              any = true;
            } else {
              std::swap(s.routes[r1][p1], s.routes[r2][p2]);
            }
          }
        }
      }
    }
    return any;
  }

  bool twoOpt(State& s) {
    bool any = false;
    for (std::size_t r = 0; r < s.routes.size(); ++r) {
      Route& route = s.routes[r];
      for (std::size_t a = 0; a + 2 < route.size() + 1; ++a) {
        for (std::size_t b = a + 2; b < route.size(); ++b) {
          std::reverse(route.begin() + static_cast<std::ptrdiff_t>(a), route.begin() + static_cast<std::ptrdiff_t>(b) + 1);
          const double c = ev_.cost(r, route);
          if (c < s.costs[r] - kEpsilon * std::max(1.0, std::abs(s.costs[r]))) {
            s.costs[r] = c;
            any = true;
          } else {
            std::reverse(route.begin() + static_cast<std::ptrdiff_t>(a), route.begin() + static_cast<std::ptrdiff_t>(b) + 1);
          }
        }
      }
    }
    return any;
  }

  // Removes some tasks: at random, related to a seed task (close in time and place), or a
  // string of consecutive tasks of one route.
  std::vector<std::size_t> ruin(State& s) {
    const std::size_t n = ev_.taskCount();
    const std::size_t most = std::clamp<std::size_t>(n * 2 / 5, 1, 30);
    const std::size_t k = std::uniform_int_distribution<std::size_t>(1, most)(rng_);
    std::vector<std::size_t> chosen;
    switch (std::uniform_int_distribution<int>(0, 2)(rng_)) {
      case 0: {
        std::vector<std::size_t> all(n);
        std::iota(all.begin(), all.end(), 0);
        std::shuffle(all.begin(), all.end(), rng_);
        chosen.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k));
        break;
      }
      case 1: {
        const auto& tasks = ev_.problem().tasks;
        const std::size_t seed = std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
        std::vector<std::pair<double, std::size_t>> by_relatedness;
        for (std::size_t i = 0; i < n; ++i) {
          const double dt = std::abs(static_cast<double>(tasks[i].window_start - tasks[seed].window_start));
          const TimeMs leg = ev_.travel(tasks[seed].exit, tasks[i].entry);
          const double dx = leg == kNoPath ? 1e15 : static_cast<double>(leg);
          by_relatedness.push_back({dt + dx, i});
        }
        std::sort(by_relatedness.begin(), by_relatedness.end());
        for (std::size_t i = 0; i < k; ++i) chosen.push_back(by_relatedness[i].second);
        break;
      }
      default: {
        std::vector<std::size_t> nonempty;
        for (std::size_t r = 0; r < s.routes.size(); ++r) {
          if (!s.routes[r].empty()) nonempty.push_back(r);
        }
        if (nonempty.empty()) break;
        const Route& route = s.routes[nonempty[std::uniform_int_distribution<std::size_t>(0, nonempty.size() - 1)(rng_)]];
        const std::size_t len = std::min(k, route.size());
        const std::size_t from = std::uniform_int_distribution<std::size_t>(0, route.size() - len)(rng_);
        chosen.assign(route.begin() + static_cast<std::ptrdiff_t>(from), route.begin() + static_cast<std::ptrdiff_t>(from + len));
        break;
      }
    }
    std::vector<bool> remove(n, false);
    for (std::size_t i : chosen) remove[i] = true;
    std::vector<std::size_t> removed;
    for (std::size_t r = 0; r < s.routes.size(); ++r) {
      Route& route = s.routes[r];
      const std::size_t before = route.size();
      for (std::size_t task : route) {
        if (remove[task]) removed.push_back(task);
      }
      std::erase_if(route, [&](std::size_t task) { return remove[task]; });
      if (route.size() != before) s.costs[r] = ev_.cost(r, route);
    }
    // Removing tasks cannot make a route infeasible here except when a first task stays
    // behind a removed one; put such routes back whole.
    for (std::size_t r = 0; r < s.routes.size(); ++r) {
      if (s.costs[r] == kInfeasibleCost) {
        s.costs[r] = 0.0;
        for (std::size_t task : s.routes[r]) removed.push_back(task);
        s.routes[r].clear();
      }
    }
    return removed;
  }

  void orderForRecreate(std::vector<std::size_t>& tasks) {
    const auto& all = ev_.problem().tasks;
    switch (std::uniform_int_distribution<int>(0, 2)(rng_)) {
      case 0: std::shuffle(tasks.begin(), tasks.end(), rng_); break;
      case 1:
        std::sort(tasks.begin(), tasks.end(), [&](std::size_t a, std::size_t b) { return all[a].window_end < all[b].window_end; });
        break;
      default:
        std::sort(tasks.begin(), tasks.end(), [&](std::size_t a, std::size_t b) { return all[a].window_start < all[b].window_start; });
        break;
    }
    std::stable_partition(tasks.begin(), tasks.end(), [&](std::size_t t) { return all[t].first; });
  }

  const RouteEvaluator& ev_;
  const SolveOptions& options_;
  const Deadline& deadline_;
  std::mt19937_64 rng_;
};

}  // namespace

bool insertCheapest(const RouteEvaluator& ev, Routes& routes, std::size_t task) {
  std::vector<double> costs(routes.size());
  for (std::size_t r = 0; r < routes.size(); ++r) costs[r] = ev.cost(r, routes[r]);
  const Insertion at = bestInsertion(ev, routes, costs, task);
  if (at.delta == kInfeasibleCost) return false;
  routes[at.robot].insert(routes[at.robot].begin() + static_cast<std::ptrdiff_t>(at.pos), task);
  return true;
}

HeuristicResult runHeuristic(const RouteEvaluator& evaluator, const SolveOptions& options,
                             const Deadline& deadline, const Routes* start) {
  Search search(evaluator, options, deadline);
  State s = search.construct(start);
  search.localSearch(s);
  s = search.lns(std::move(s));
  std::sort(s.unassigned.begin(), s.unassigned.end());
  return {std::move(s.routes), std::move(s.unassigned), s.cost};
}

}  // namespace cobot::scheduling::detail
