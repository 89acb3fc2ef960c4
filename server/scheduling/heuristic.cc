#include "server/scheduling/internal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>

namespace cobot::scheduling::detail {
namespace {

constexpr double kEpsilon = 1e-9;
constexpr double kBlinkRate = 0.01;  // SISR's
// Record-to-record acceptance: a state within this share of the best's non-vehicle cost,
// shrinking to 0 as the run proceeds; wider when polishing after route elimination (chosen on
// r201, rc201 and rc102 at 30 s: 0.01 stalls on r201, 0.06 wanders off on rc102).
constexpr double kThreshold = 0.01;
constexpr double kPolishThreshold = 0.03;

struct Insertion {
  std::size_t robot = 0;
  std::size_t pos = 0;                  // before routes[robot][pos]
  std::size_t task = 0;                 // the task, or the pair's pickup
  std::optional<std::size_t> delivery;  // a pair's delivery, before routes[robot][delivery_pos]
  std::size_t delivery_pos = 0;
  double delta = kInfeasibleCost;
};

using Profiles = std::vector<RouteProfile>;  // one per route, kept up to date with it

void profileAll(const RouteEvaluator& ev, const Routes& routes, Profiles& profiles) {
  profiles.resize(routes.size());
  for (std::size_t r = 0; r < routes.size(); ++r) ev.profile(r, routes[r], profiles[r]);
}

// Skips a position now and then (SISR's blinks, Christiaens & Vanden Berghe): each one with
// probability `rate`, drawn as geometric gaps between skips.
class Blinks {
 public:
  Blinks(std::mt19937_64& rng, double rate) : rng_(rng), gap_(rate) { until_ = gap_(rng_); }
  bool skip() {
    if (until_-- != 0) return false;
    until_ = gap_(rng_);
    return true;
  }

 private:
  std::mt19937_64& rng_;
  std::geometric_distribution<std::size_t> gap_;
  std::size_t until_ = 0;
};

// A task, or a pickup-and-delivery pair, to be inserted as one.
struct Unit {
  std::size_t pickup = 0;  // the task, or the pair's pickup
  std::optional<std::size_t> delivery;
};

Unit unitOf(const RouteEvaluator& ev, std::size_t task, bool with_partner) {
  if (!with_partner) return {task, std::nullopt};
  const std::size_t other = *ev.partner(task);
  return ev.isPickup(task) ? Unit{task, other} : Unit{other, task};
}

// The cheapest place of `unit` on robot r (delta kInfeasibleCost if none), its positions
// skipped now and then if `blinks` is given.
Insertion bestOnRoute(const RouteEvaluator& ev, const Routes& routes, const Profiles& profiles,
                      const std::vector<double>& costs, std::size_t r, const Unit& unit, Blinks* blinks = nullptr) {
  Insertion best;
  const auto [pickup, delivery] = unit;
  if (!ev.allowed(pickup, r)) return best;
  const Route& route = routes[r];
  const std::size_t last = ev.problem().tasks[pickup].first ? 0 : route.size();
  for (std::size_t pos = 0; pos <= last; ++pos) {
    if (!delivery) {
      if (blinks && blinks->skip()) continue;
      const double c = ev.costWithInsert(profiles[r], route, pos, pickup);
      if (c != kInfeasibleCost && c - costs[r] < best.delta) best = {r, pos, pickup, std::nullopt, 0, c - costs[r]};
      continue;
    }
    for (std::size_t dpos = pos; dpos <= route.size(); ++dpos) {
      if (blinks && blinks->skip()) continue;
      std::size_t failed_at = 0;
      const double c = ev.costWithInsertPair(profiles[r], route, pos, pickup, dpos, *delivery, &failed_at);
      if (c != kInfeasibleCost) {
        if (c - costs[r] < best.delta) best = {r, pos, pickup, delivery, dpos, c - costs[r]};
        continue;
      }
      // Failed at or before the delivery: carrying the load further only delays it more
      // (travel times obey the triangle inequality on real maps) and keeps the same prefix.
      if (failed_at <= dpos + 1) break;
    }
  }
  return best;
}

// The cheapest place of `task`, or with `with_partner` of its whole pickup-and-delivery pair,
// on a robot not marked in `closed` (if given).
Insertion bestInsertion(const RouteEvaluator& ev, const Routes& routes, const Profiles& profiles,
                        const std::vector<double>& costs, std::size_t task, bool with_partner = false,
                        const std::vector<bool>* closed = nullptr, Blinks* blinks = nullptr) {
  Insertion best;
  const Unit unit = unitOf(ev, task, with_partner);
  for (std::size_t r = 0; r < routes.size(); ++r) {
    if (closed && (*closed)[r]) continue;
    const Insertion here = bestOnRoute(ev, routes, profiles, costs, r, unit, blinks);
    if (here.delta < best.delta) best = here;
  }
  return best;
}

void apply(const RouteEvaluator& ev, const Insertion& at, Routes& routes, Profiles& profiles,
           std::vector<double>& costs) {
  Route& route = routes[at.robot];
  if (at.delivery) route.insert(route.begin() + static_cast<std::ptrdiff_t>(at.delivery_pos), *at.delivery);
  route.insert(route.begin() + static_cast<std::ptrdiff_t>(at.pos), at.task);
  costs[at.robot] += at.delta;
  ev.profile(at.robot, route, profiles[at.robot]);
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
      : ev_(ev),
        options_(options),
        deadline_(deadline),
        rng_(options.seed),
        began_(SteadyClock::now()),
        pending_(ev.taskCount(), false),
        closed_(ev.robotCount(), false),
        absences_(ev.taskCount(), 0) {}

  State construct(const Routes* start) {
    State s;
    s.routes.assign(ev_.robotCount(), {});
    s.costs.assign(ev_.robotCount(), 0.0);
    std::vector<bool> placed(ev_.taskCount(), false);
    if (start) {
      // Keep each route's tasks in their order as long as they still fit; a pickup whose
      // delivery did not stay is dropped too, and a route still infeasible then is dropped.
      for (std::size_t r = 0; r < start->size() && r < s.routes.size(); ++r) {
        Route& route = s.routes[r];
        for (std::size_t task : (*start)[r]) {
          route.push_back(task);
          if (!ev_.feasiblePrefix(r, route)) route.pop_back();
        }
        std::erase_if(route, [&](std::size_t task) {
          const auto partner = ev_.partner(task);
          return partner && std::find(route.begin(), route.end(), *partner) == route.end();
        });
        if (ev_.cost(r, route) == kInfeasibleCost) route.clear();
        for (std::size_t task : route) placed[task] = true;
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

  // Inserts each task in turn at its cheapest place (positions skipped now and then with
  // `blinks`); a task whose partner is among `tasks` too goes in together with it.
  void insertAll(State& s, const std::vector<std::size_t>& tasks, Blinks* blinks = nullptr) {
    profileAll(ev_, s.routes, profiles_);
    for (const Unit& unit : unitsOf(tasks)) {
      const Insertion at =
          bestInsertion(ev_, s.routes, profiles_, s.costs, unit.pickup, unit.delivery.has_value(), &closed_, blinks);
      if (at.delta == kInfeasibleCost) {
        leaveOut(s, unit);
        continue;
      }
      apply(ev_, at, s.routes, profiles_, s.costs);
    }
    total(s);
  }

  // Regret-k insertion: of the tasks left, the one that would lose most if it missed its
  // best robot (the sum, over its 2nd..k-th best robots, of how much more each costs) goes in
  // next, at its cheapest place; tasks with fewer than k robots left go first, fewest first.
  void insertByRegret(State& s, const std::vector<std::size_t>& tasks, std::size_t k, Blinks* blinks) {
    profileAll(ev_, s.routes, profiles_);
    const std::vector<Unit> units = unitsOf(tasks);
    const std::size_t robots = s.routes.size();
    std::vector<Insertion> best(units.size() * robots);  // of unit u on robot r at u * robots + r
    const auto place = [&](std::size_t u, std::size_t r) {
      best[u * robots + r] =
          closed_[r] ? Insertion{} : bestOnRoute(ev_, s.routes, profiles_, s.costs, r, units[u], blinks);
    };
    for (std::size_t u = 0; u < units.size(); ++u) {
      for (std::size_t r = 0; r < robots; ++r) place(u, r);
    }
    std::vector<bool> done(units.size(), false);
    for (std::size_t step = 0; step < units.size(); ++step) {
      std::optional<std::size_t> chosen;
      std::size_t chosen_options = 0;
      double chosen_regret = 0.0;
      for (std::size_t u = 0; u < units.size(); ++u) {
        if (done[u]) continue;
        std::array<double, 3> cheapest;  // the k cheapest deltas over robots, ascending
        cheapest.fill(kInfeasibleCost);
        for (std::size_t r = 0; r < robots; ++r) {
          double delta = best[u * robots + r].delta;
          for (std::size_t i = 0; i < k && delta < kInfeasibleCost; ++i) {
            if (delta < cheapest[i]) std::swap(delta, cheapest[i]);
          }
        }
        if (cheapest[0] == kInfeasibleCost) continue;
        std::size_t options = 1;
        double regret = 0.0;
        for (std::size_t i = 1; i < k && cheapest[i] < kInfeasibleCost; ++i, ++options)
          regret += cheapest[i] - cheapest[0];
        if (!chosen || options < chosen_options || (options == chosen_options && regret > chosen_regret)) {
          chosen = u;
          chosen_options = options;
          chosen_regret = regret;
        }
      }
      if (!chosen) break;
      done[*chosen] = true;
      const Insertion* at = &best[*chosen * robots];
      for (std::size_t r = 1; r < robots; ++r) {
        if (best[*chosen * robots + r].delta < at->delta) at = &best[*chosen * robots + r];
      }
      const std::size_t robot = at->robot;
      apply(ev_, *at, s.routes, profiles_, s.costs);
      for (std::size_t u = 0; u < units.size(); ++u) {
        if (!done[u]) place(u, robot);
      }
    }
    for (std::size_t u = 0; u < units.size(); ++u) {
      if (!done[u]) leaveOut(s, units[u]);
    }
    total(s);
  }

  // When vehicles cost: empties one route at a time (the shorter of two), its robot and the
  // unused ones closed, and lets ruin-and-recreate spread its tasks over the others; keeps
  // each success (polished by another search). Gives up after twice as many failures in a
  // row as routes are in use or when half the budget has passed, then polishes the distance
  // with ruin-and-recreate to the deadline, its threshold starting wider and shrinking over
  // that time. With an iteration cap it gives up after as many failures in a row as routes
  // are in use, without the polish (so runs repeat).
  State eliminateRoutes(State best) {
    if (ev_.problem().objective.vehicle <= 0.0 || !best.unassigned.empty()) return best;
    std::size_t failures = 0;
    const bool capped = options_.max_iterations.has_value();
    const auto attempts_until = began_ + (deadline_.at - began_) / 2;
    const std::size_t patience = capped ? 1 : 2;  // failures in a row per route in use
    while (!deadline_.expired() && failures < patience * usedRoutes(best) &&
           (capped || SteadyClock::now() < attempts_until) && usedRoutes(best) > 1) {
      State attempt = best;
      const Route* a = randomRoute(attempt);
      const Route* b = randomRoute(attempt);
      const auto victim = static_cast<std::size_t>((a->size() <= b->size() ? a : b) - attempt.routes.data());
      for (std::size_t r = 0; r < attempt.routes.size(); ++r) closed_[r] = r == victim || attempt.routes[r].empty();
      attempt.unassigned = std::move(attempt.routes[victim]);
      attempt.routes[victim].clear();
      attempt.costs[victim] = 0.0;
      total(attempt);
      State found = lns(std::move(attempt));
      closed_.assign(closed_.size(), false);
      if (found.unassigned.empty()) {
        best = lns(std::move(found));
        failures = 0;
      } else {
        ++failures;
      }
    }
    if (!capped) best = lns(std::move(best), SteadyClock::now(), false, kPolishThreshold);
    return best;
  }

  // Moves one task (or pickup-and-delivery pair) to its best place anywhere, swaps two
  // tasks, reverses segments, hands whole routes between robots, until none of these improves.
  void localSearch(State& s) {
    bool improved = true;
    while (improved && !deadline_.expired()) {
      improved = relocate(s) | swap(s) | twoOpt(s) | exchangeRoutes(s);
    }
    total(s);
  }

  // Ruin-and-recreate from `current`; its acceptance threshold (`start_threshold` of the
  // non-vehicle cost at first) shrinks with the time from `from` (default: the start of the
  // search) to the deadline, or with the iteration cap.
  // Stops at the deadline, the cap, or (if `converge`) after 1000 + 20·n idle iterations.
  State lns(State current, std::optional<SteadyClock::time_point> from = std::nullopt, bool converge = true,
            double start_threshold = kThreshold) {
    State best = current;
    const std::size_t n = ev_.taskCount();
    if (n == 0) return best;
    const std::size_t idle_limit = converge ? 1000 + 20 * n : std::numeric_limits<std::size_t>::max();
    const SteadyClock::time_point since = from.value_or(began_);
    const std::size_t cap = options_.max_iterations.value_or(std::numeric_limits<std::size_t>::max());
    std::size_t idle = 0;
    for (std::size_t it = 0; it < cap && idle < idle_limit; ++it, ++idle) {
      if (deadline_.expired()) break;
      State candidate = current;
      std::vector<std::size_t> removed = ruin(candidate);
      removed.insert(removed.end(), candidate.unassigned.begin(), candidate.unassigned.end());
      candidate.unassigned.clear();
      recreate(candidate, removed);
      // Record-to-record acceptance: a slightly worse state may be taken to move on; the
      // threshold shrinks as the run proceeds.
      // The threshold follows the part of the cost the search trades off (not the vehicle
      // term, which dwarfs distances under vehicles-then-distance).
      const double threshold =
          start_threshold * (1.0 - progress(since, it, cap)) * std::abs(best.cost - vehicleCost(best));
      // While tasks are left out (a route being eliminated), also a state that leaves out no
      // more of them, and ones left out less often so far (SISR's absences).
      for (std::size_t task : candidate.unassigned) ++absences_[task];
      const bool accept =
          candidate.betterThan(current) ||
          (candidate.unassigned.size() == best.unassigned.size() && candidate.cost < best.cost + threshold) ||
          (!candidate.unassigned.empty() && candidate.unassigned.size() <= current.unassigned.size() &&
           absences(candidate) < absences(current));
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

  std::uint64_t absences(const State& s) const {
    std::uint64_t sum = 0;
    for (std::size_t task : s.unassigned) sum += absences_[task];
    return sum;
  }

  static std::size_t usedRoutes(const State& s) {
    return static_cast<std::size_t>(
        std::count_if(s.routes.begin(), s.routes.end(), [](const Route& r) { return !r.empty(); }));
  }

  double vehicleCost(const State& s) const {
    return ev_.problem().objective.vehicle * static_cast<double>(usedRoutes(s));
  }

  // How far the run is, in [0, 1]: by the iteration cap or by the time budget.
  double progress(SteadyClock::time_point since, std::size_t it, std::size_t cap) const {
    double by_time = 0.0;
    const double total_s = std::chrono::duration<double>(deadline_.at - since).count();
    if (total_s > 0.0 && total_s < 1e6) {
      by_time = std::chrono::duration<double>(SteadyClock::now() - since).count() / total_s;
    }
    const double by_count =
        cap == std::numeric_limits<std::size_t>::max() ? 0.0 : static_cast<double>(it) / static_cast<double>(cap);
    return std::clamp(std::max(by_time, by_count), 0.0, 1.0);
  }

  bool relocate(State& s) {
    bool any = false;
    profileAll(ev_, s.routes, profiles_);
    for (std::size_t r = 0; r < s.routes.size(); ++r) {
      for (std::size_t p = 0; p < s.routes[r].size(); ++p) {
        const std::size_t task = s.routes[r][p];
        // A pair moves as a whole, taken at its pickup.
        const auto partner = ev_.partner(task);
        if (partner && !ev_.isPickup(task)) continue;
        Route without = s.routes[r];
        without.erase(without.begin() + static_cast<std::ptrdiff_t>(p));
        if (partner) std::erase(without, *partner);
        const double removed_cost = ev_.cost(r, without);
        if (removed_cost == kInfeasibleCost) continue;
        std::swap(s.routes[r], without);
        const double saved = s.costs[r] - removed_cost;
        const double old_cost = s.costs[r];
        s.costs[r] = removed_cost;
        std::swap(profiles_[r], spare_profile_);
        ev_.profile(r, s.routes[r], profiles_[r]);
        const Insertion at = bestInsertion(ev_, s.routes, profiles_, s.costs, task, partner.has_value(), &closed_);
        if (at.delta < saved - kEpsilon * std::max(1.0, std::abs(old_cost))) {
          apply(ev_, at, s.routes, profiles_, s.costs);
          any = true;
        } else {
          std::swap(s.routes[r], without);
          std::swap(profiles_[r], spare_profile_);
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

  // Robots that start (or end) in different places may do each other's routes better.
  bool exchangeRoutes(State& s) {
    bool any = false;
    for (std::size_t r1 = 0; r1 < s.routes.size(); ++r1) {
      for (std::size_t r2 = r1 + 1; r2 < s.routes.size(); ++r2) {
        if ((s.routes[r1].empty() && s.routes[r2].empty()) || closed_[r1] || closed_[r2]) continue;
        const double c1 = ev_.cost(r1, s.routes[r2]);
        const double c2 = ev_.cost(r2, s.routes[r1]);
        const double before = s.costs[r1] + s.costs[r2];
        if (c1 + c2 < before - kEpsilon * std::max(1.0, std::abs(before))) {
          std::swap(s.routes[r1], s.routes[r2]);
          s.costs[r1] = c1;
          s.costs[r2] = c2;
          any = true;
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
          std::reverse(route.begin() + static_cast<std::ptrdiff_t>(a),
                       route.begin() + static_cast<std::ptrdiff_t>(b) + 1);
          const double c = ev_.cost(r, route);
          if (c < s.costs[r] - kEpsilon * std::max(1.0, std::abs(s.costs[r]))) {
            s.costs[r] = c;
            any = true;
          } else {
            std::reverse(route.begin() + static_cast<std::ptrdiff_t>(a),
                         route.begin() + static_cast<std::ptrdiff_t>(b) + 1);
          }
        }
      }
    }
    return any;
  }

  // Removes some tasks: at random, related to a seed task (close in time and place), a string
  // of consecutive tasks of one route, or (when vehicles cost) the shorter of two routes
  // whole, so that its tasks may find room on the others. A pair goes out as a whole.
  std::vector<std::size_t> ruin(State& s) {
    const std::size_t n = ev_.taskCount();
    const std::size_t most = std::clamp<std::size_t>(n * 2 / 5, 1, 30);
    const std::size_t k = std::uniform_int_distribution<std::size_t>(1, most)(rng_);
    std::vector<std::size_t> chosen;
    const int kinds = ev_.problem().objective.vehicle > 0.0 ? 5 : 4;
    switch (std::uniform_int_distribution<int>(0, kinds - 1)(rng_)) {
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
      case 2: {
        const Route* route = randomRoute(s);
        if (!route) break;
        const std::size_t len = std::min(k, route->size());
        const std::size_t from = std::uniform_int_distribution<std::size_t>(0, route->size() - len)(rng_);
        chosen.assign(route->begin() + static_cast<std::ptrdiff_t>(from),
                      route->begin() + static_cast<std::ptrdiff_t>(from + len));
        break;
      }
      case 3: stringsNear(s, k, chosen); break;
      default: {
        const Route* a = randomRoute(s);
        const Route* b = randomRoute(s);
        if (a && b) chosen = a->size() <= b->size() ? *a : *b;
        break;
      }
    }
    std::vector<bool> remove(n, false);
    for (std::size_t i : chosen) {
      remove[i] = true;
      if (const auto partner = ev_.partner(i)) remove[*partner] = true;
    }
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

  // Strings of consecutive tasks on several routes, around a seed task and the tasks nearest
  // it, about `k` tasks in all (SISR's adjacent string removal, Christiaens & Vanden Berghe).
  void stringsNear(const State& s, std::size_t k, std::vector<std::size_t>& chosen) {
    const std::size_t n = ev_.taskCount();
    constexpr std::size_t kNowhere = std::numeric_limits<std::size_t>::max();
    std::vector<std::size_t> route_of(n, kNowhere), pos_of(n, 0);
    std::size_t used = 0, planned = 0;
    for (std::size_t r = 0; r < s.routes.size(); ++r) {
      for (std::size_t p = 0; p < s.routes[r].size(); ++p) {
        route_of[s.routes[r][p]] = r;
        pos_of[s.routes[r][p]] = p;
      }
      used += s.routes[r].empty() ? 0 : 1;
      planned += s.routes[r].size();
    }
    if (used == 0) return;
    const std::size_t max_length = std::clamp<std::size_t>(planned / used, 1, 10);
    const double most_strings =
        std::max(1.0, 4.0 * static_cast<double>(k) / (1.0 + static_cast<double>(max_length)) - 1.0);
    const auto strings =
        static_cast<std::size_t>(std::uniform_real_distribution<double>(1.0, most_strings + 1.0)(rng_));
    std::vector<bool> ruined(s.routes.size(), false);
    std::size_t done = 0;
    for (std::size_t task : neighboursOf(std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_))) {
      if (done >= strings) break;
      const std::size_t r = route_of[task];
      if (r == kNowhere || ruined[r]) continue;
      const Route& route = s.routes[r];
      const std::size_t length =
          std::uniform_int_distribution<std::size_t>(1, std::min(route.size(), max_length))(rng_);
      const std::size_t p = pos_of[task];
      const std::size_t from = std::uniform_int_distribution<std::size_t>(p + 1 >= length ? p + 1 - length : 0,
                                                                          std::min(p, route.size() - length))(rng_);
      chosen.insert(chosen.end(), route.begin() + static_cast<std::ptrdiff_t>(from),
                    route.begin() + static_cast<std::ptrdiff_t>(from + length));
      ruined[r] = true;
      ++done;
    }
  }

  // The tasks by travel from `seed`'s exit to their entry, `seed` first; computed when first asked.
  const std::vector<std::size_t>& neighboursOf(std::size_t seed) {
    if (neighbours_.empty()) neighbours_.resize(ev_.taskCount());
    std::vector<std::size_t>& out = neighbours_[seed];
    if (!out.empty()) return out;
    const auto& tasks = ev_.problem().tasks;
    out.resize(tasks.size());
    std::iota(out.begin(), out.end(), 0);
    const auto distance = [&](std::size_t i) {
      return i == seed ? TimeMs{-1} : ev_.travel(tasks[seed].exit, tasks[i].entry);
    };
    std::stable_sort(out.begin(), out.end(), [&](std::size_t a, std::size_t b) { return distance(a) < distance(b); });
    return out;
  }

  const Route* randomRoute(const State& s) {
    std::vector<std::size_t> nonempty;
    for (std::size_t r = 0; r < s.routes.size(); ++r) {
      if (!s.routes[r].empty()) nonempty.push_back(r);
    }
    if (nonempty.empty()) return nullptr;
    return &s.routes[nonempty[std::uniform_int_distribution<std::size_t>(0, nonempty.size() - 1)(rng_)]];
  }

  // The tasks as units to insert, in their order: a task whose partner is among them too
  // goes in with it, as one unit at the first of the two.
  std::vector<Unit> unitsOf(const std::vector<std::size_t>& tasks) {
    for (std::size_t task : tasks) pending_[task] = true;
    std::vector<Unit> units;
    for (std::size_t task : tasks) {
      if (!pending_[task]) continue;
      const auto partner = ev_.partner(task);
      const bool with_partner = partner && pending_[*partner];
      pending_[task] = false;
      if (with_partner) pending_[*partner] = false;
      units.push_back(unitOf(ev_, task, with_partner));
    }
    return units;
  }

  static void leaveOut(State& s, const Unit& unit) {
    s.unassigned.push_back(unit.pickup);
    if (unit.delivery) s.unassigned.push_back(*unit.delivery);
  }

  // Puts the removed tasks back: greedily in a random, deadline or window-start order, or by
  // regret-2 or regret-3; with blinks.
  void recreate(State& s, std::vector<std::size_t>& tasks) {
    Blinks blinks(rng_, kBlinkRate);
    const int how = std::uniform_int_distribution<int>(0, 3)(rng_);
    if (how >= 2) {
      std::shuffle(tasks.begin(), tasks.end(), rng_);
      std::stable_partition(tasks.begin(), tasks.end(), [&](std::size_t t) { return ev_.problem().tasks[t].first; });
      insertByRegret(s, tasks, how == 2 ? 2 : 3, &blinks);
      return;
    }
    orderForRecreate(tasks);
    insertAll(s, tasks, &blinks);
  }

  void orderForRecreate(std::vector<std::size_t>& tasks) {
    const auto& all = ev_.problem().tasks;
    switch (std::uniform_int_distribution<int>(0, 2)(rng_)) {
      case 0: std::shuffle(tasks.begin(), tasks.end(), rng_); break;
      case 1:
        std::sort(tasks.begin(), tasks.end(),
                  [&](std::size_t a, std::size_t b) { return all[a].window_end < all[b].window_end; });
        break;
      default:
        std::sort(tasks.begin(), tasks.end(),
                  [&](std::size_t a, std::size_t b) { return all[a].window_start < all[b].window_start; });
        break;
    }
    std::stable_partition(tasks.begin(), tasks.end(), [&](std::size_t t) { return all[t].first; });
  }

  const RouteEvaluator& ev_;
  const SolveOptions& options_;
  const Deadline& deadline_;
  std::mt19937_64 rng_;
  SteadyClock::time_point began_;
  std::vector<bool> pending_;                         // insertAll's scratch: tasks still to insert
  std::vector<bool> closed_;                          // robots no task may be inserted on (route elimination)
  Profiles profiles_;                                 // of the routes being inserted into
  std::vector<std::vector<std::size_t>> neighbours_;  // neighboursOf's, per seed task
  std::vector<std::uint64_t> absences_;               // per task: how many recreates left it out
  RouteProfile spare_profile_;                        // relocate's: the route before the task left it
};

}  // namespace

bool insertCheapest(const RouteEvaluator& ev, Routes& routes, std::size_t task) {
  Profiles profiles;
  profileAll(ev, routes, profiles);
  std::vector<double> costs(routes.size());
  for (std::size_t r = 0; r < routes.size(); ++r) costs[r] = profiles[r].cost;
  const auto partner = ev.partner(task);
  const bool with_partner = partner && std::none_of(routes.begin(), routes.end(), [&](const Route& route) {
                              return std::find(route.begin(), route.end(), *partner) != route.end();
                            });
  const Insertion at = bestInsertion(ev, routes, profiles, costs, task, with_partner);
  if (at.delta == kInfeasibleCost) return false;
  apply(ev, at, routes, profiles, costs);
  return true;
}

HeuristicResult runHeuristic(const RouteEvaluator& evaluator, const SolveOptions& options, const Deadline& deadline,
                             const Routes* start) {
  Search search(evaluator, options, deadline);
  State s = search.construct(start);
  search.localSearch(s);
  s = search.lns(std::move(s));
  s = search.eliminateRoutes(std::move(s));
  std::sort(s.unassigned.begin(), s.unassigned.end());
  return {std::move(s.routes), std::move(s.unassigned), s.cost};
}

}  // namespace cobot::scheduling::detail
