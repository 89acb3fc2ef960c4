// The exact model, solved with CBC. A two-index arc flow (robot start -> task, task -> task,
// task -> end) with one start time per task, as SCHEDULING.md measured to work best for
// several robots; with one robot it also carries the disjunctive ordering binaries of the
// paper's model (and fixed-order rows where only one order of a pair is possible), which
// is what proves one-robot instances quickly.
#include "server/scheduling/internal.h"

#include <CbcEventHandler.hpp>
#include <CbcHeuristic.hpp>
#include <CbcHeuristicLocal.hpp>
#include <CbcModel.hpp>
#include <CglClique.hpp>
#include <CglFlowCover.hpp>
#include <CglGomory.hpp>
#include <CglKnapsackCover.hpp>
#include <CglMixedIntegerRounding2.hpp>
#include <CglProbing.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>

namespace cobot::scheduling::detail {
namespace {

constexpr double kInf = 1e30;

// Stops branch and bound at our own deadline: CBC's limit alone overshot on a loaded machine.
class Watchdog final : public CbcEventHandler {
 public:
  explicit Watchdog(const Deadline& deadline) : deadline_(deadline) {}
  CbcAction event(CbcEvent) override { return deadline_.expired() ? stop : noAction; }
  CbcEventHandler* clone() const override { return new Watchdog(*this); }

 private:
  Deadline deadline_;
};

// A linear program under construction, in the shape CBC loads.
struct Model {
  std::vector<double> lower, upper, cost;
  std::vector<bool> integer;
  CoinPackedMatrix rows{false, 0, 0};
  std::vector<double> row_lower, row_upper;

  int column(double lo, double hi, double c, bool is_integer) {
    lower.push_back(lo);
    upper.push_back(hi);
    cost.push_back(c);
    integer.push_back(is_integer);
    return static_cast<int>(lower.size()) - 1;
  }
  void row(std::vector<std::pair<int, double>> terms, double lo, double hi) {
    std::vector<int> index;
    std::vector<double> value;
    for (auto [col, v] : terms) {
      if (v == 0.0) continue;
      index.push_back(col);
      value.push_back(v);
    }
    rows.setDimensions(rows.getNumRows(), static_cast<int>(lower.size()));
    rows.appendRow(static_cast<int>(index.size()), index.data(), value.data());
    row_lower.push_back(lo);
    row_upper.push_back(hi);
  }
};

struct Arc {
  std::size_t from;  // node: task index, or robot start n + r
  std::size_t to;    // node: task index, or end (n + R + r, or n + R for the shared sink)
  int column = -1;
};

// Shortest times between locations, also through task blocks (entry -> exit in its duration):
// a valid lower bound on any way a robot gets from one place to another.
std::vector<std::vector<TimeMs>> closure(const Problem& problem) {
  const std::size_t n = problem.travel.size();
  std::vector<std::vector<TimeMs>> d = problem.travel.ms;
  for (const Task& task : problem.tasks) d[task.entry][task.exit] = std::min(d[task.entry][task.exit], task.duration);
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      if (d[i][k] == kNoPath) continue;
      for (std::size_t j = 0; j < n; ++j) {
        if (d[k][j] != kNoPath) d[i][j] = std::min(d[i][j], d[i][k] + d[k][j]);
      }
    }
  }
  return d;
}

std::mutex cbc_mutex;  // CBC keeps some global state; one solve at a time.

}  // namespace

std::optional<std::string> mipUnsupported(const Problem& problem) {
  if (problem.travel.size() > 400) return "more than 400 locations";
  if (!problem.pairs.empty()) return "pickup-and-delivery pairs";
  for (const Robot& robot : problem.robots) {
    if (robot.capacity) return "robot capacities";
  }
  return std::nullopt;
}

MipOutcome solveMip(const RouteEvaluator& ev, const Routes* warm_start, const Deadline& deadline) {
  const Problem& problem = ev.problem();
  const std::size_t n = ev.taskCount();
  const std::size_t robots = ev.robotCount();
  const Objective& objective = problem.objective;
  MipOutcome outcome;
  if (n == 0) {
    outcome.routes = Routes(robots);
    outcome.proven_optimal = true;
    outcome.bound = 0.0;
    return outcome;
  }

  const auto dist = closure(problem);
  const bool per_robot_ends = std::any_of(problem.robots.begin(), problem.robots.end(),
                                          [](const Robot& r) { return r.end_location.has_value(); });
  std::vector<std::optional<std::size_t>> first_of(robots);
  for (std::size_t i = 0; i < n; ++i) {
    if (problem.tasks[i].first) first_of[*ev.pinnedRobot(i)] = i;
  }

  // Bounds of each start time.
  std::vector<double> lb(n), ub(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Task& task = problem.tasks[i];
    TimeMs earliest = std::numeric_limits<TimeMs>::max();
    TimeMs latest = task.window_end - task.duration;
    TimeMs latest_by_end = std::numeric_limits<TimeMs>::min();
    for (std::size_t r = 0; r < robots; ++r) {
      if (!ev.allowed(i, r)) continue;
      const Robot& robot = problem.robots[r];
      if (dist[robot.location][task.entry] != kNoPath)
        earliest = std::min(earliest, ev.freeAt(r) + dist[robot.location][task.entry]);
      if (!robot.end_location) {
        latest_by_end = std::numeric_limits<TimeMs>::max();
      } else if (dist[task.exit][*robot.end_location] != kNoPath) {
        latest_by_end = std::max(latest_by_end, robot.end_by - task.duration - dist[task.exit][*robot.end_location]);
      }
    }
    latest = std::min(latest, latest_by_end);
    if (earliest == std::numeric_limits<TimeMs>::max() || std::max(earliest, task.window_start) > latest) {
      outcome.proven_infeasible = true;
      return outcome;
    }
    lb[i] = static_cast<double>(std::max(earliest, task.window_start));
    ub[i] = static_cast<double>(latest);
  }

  Model m;
  double constant = 0.0;
  std::vector<int> t(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Task& task = problem.tasks[i];
    t[i] = m.column(lb[i], ub[i], objective.delay * task.priority, false);
    constant -= objective.delay * task.priority * static_cast<double>(task.window_start);
  }

  const std::size_t start_node = n;
  const std::size_t end_node = n + robots;  // + r with per-robot ends
  std::vector<Arc> arcs;
  std::vector<std::vector<int>> arc_of(n, std::vector<int>(n, -1));  // task -> task arc index
  auto add_arc = [&](std::size_t from, std::size_t to, double travel, double fixed, double lo) {
    Arc arc{from, to, m.column(lo, 1.0, objective.travel * travel + fixed, true)};
    arcs.push_back(arc);
    return static_cast<int>(arcs.size()) - 1;
  };
  // Start arcs.
  for (std::size_t r = 0; r < robots; ++r) {
    const Robot& robot = problem.robots[r];
    for (std::size_t i = 0; i < n; ++i) {
      if (!ev.allowed(i, r) || (first_of[r] && *first_of[r] != i)) continue;
      const TimeMs c = problem.travel(robot.location, problem.tasks[i].entry);
      if (c == kNoPath || static_cast<double>(ev.freeAt(r) + c) > ub[i]) continue;
      add_arc(start_node + r, i, static_cast<double>(c), objective.vehicle, first_of[r] ? 1.0 : 0.0);
    }
  }
  // Task arcs.
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j || problem.tasks[j].first) continue;
      const auto pi = ev.pinnedRobot(i), pj = ev.pinnedRobot(j);
      if (pi && pj && *pi != *pj) continue;
      const TimeMs c = problem.travel(problem.tasks[i].exit, problem.tasks[j].entry);
      if (c == kNoPath || lb[i] + static_cast<double>(problem.tasks[i].duration + c) > ub[j]) continue;
      arc_of[i][j] = add_arc(i, j, static_cast<double>(c), 0.0, 0.0);
    }
  }
  // End arcs.
  for (std::size_t i = 0; i < n; ++i) {
    if (!per_robot_ends) {
      add_arc(i, end_node, 0.0, 0.0, 0.0);
      continue;
    }
    for (std::size_t r = 0; r < robots; ++r) {
      const Robot& robot = problem.robots[r];
      if (!ev.allowed(i, r)) continue;
      const TimeMs c = robot.end_location ? problem.travel(problem.tasks[i].exit, *robot.end_location) : 0;
      if (c == kNoPath ||
          lb[i] + static_cast<double>(problem.tasks[i].duration + c) > static_cast<double>(robot.end_by))
        continue;
      add_arc(i, end_node + r, static_cast<double>(c), 0.0, 0.0);
    }
  }

  // Flow: every task entered and left once; each robot leaves its start at most once.
  std::vector<std::vector<std::pair<int, double>>> in(n), out(n), robot_out(robots), robot_in(robots);
  for (const Arc& arc : arcs) {
    if (arc.to < n) in[arc.to].push_back({arc.column, 1.0});
    if (arc.from < n) out[arc.from].push_back({arc.column, 1.0});
    if (arc.from >= start_node && arc.from < end_node) robot_out[arc.from - start_node].push_back({arc.column, 1.0});
    if (per_robot_ends && arc.to >= end_node) robot_in[arc.to - end_node].push_back({arc.column, 1.0});
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (in[i].empty() || out[i].empty()) {
      outcome.proven_infeasible = true;
      return outcome;
    }
    m.row(in[i], 1.0, 1.0);
    m.row(out[i], 1.0, 1.0);
  }
  for (std::size_t r = 0; r < robots; ++r) {
    m.row(robot_out[r], 0.0, 1.0);
    if (per_robot_ends) {
      auto balance = robot_in[r];
      for (auto [col, v] : robot_out[r]) balance.push_back({col, -v});
      m.row(balance, 0.0, 0.0);
    }
  }

  // Time along arcs.
  for (const Arc& arc : arcs) {
    if (arc.from >= start_node && arc.from < end_node) {
      const std::size_t r = arc.from - start_node, i = arc.to;
      const double ready =
          static_cast<double>(ev.freeAt(r) + problem.travel(problem.robots[r].location, problem.tasks[i].entry));
      const double big = ready - lb[i];
      if (big > 0) m.row({{t[i], 1.0}, {arc.column, -big}}, ready - big, kInf);
    } else if (arc.to < n) {
      // t_i - t_j + M x_ij + alpha x_ji <= M - s_ij, lifted with x_ji: a schedule whose tasks
      // start as early as possible (always as good) has t_i <= max(t_j + s_ji, lb_i) when j
      // comes right before i.
      const std::size_t i = arc.from, j = arc.to;
      const double s_ij = static_cast<double>(problem.tasks[i].duration +
                                              problem.travel(problem.tasks[i].exit, problem.tasks[j].entry));
      const double big = ub[i] - lb[j] + s_ij;
      std::vector<std::pair<int, double>> terms{{t[i], 1.0}, {t[j], -1.0}, {arc.column, big}};
      if (const int back = arc_of[j][i]; back >= 0) {
        const double s_ji = static_cast<double>(problem.tasks[j].duration +
                                                problem.travel(problem.tasks[j].exit, problem.tasks[i].entry));
        const double alpha = big - s_ij - std::max(s_ji, lb[i] - lb[j]);
        if (alpha > 0) terms.push_back({arcs[static_cast<std::size_t>(back)].column, alpha});
      }
      m.row(terms, -kInf, big - s_ij);
    } else if (per_robot_ends) {
      const std::size_t i = arc.from, r = arc.to - end_node;
      const Robot& robot = problem.robots[r];
      if (!robot.end_location) continue;
      const double finish =
          static_cast<double>(problem.tasks[i].duration + problem.travel(problem.tasks[i].exit, *robot.end_location));
      const double big = ub[i] + finish - static_cast<double>(robot.end_by);
      if (big > 0) m.row({{t[i], 1.0}, {arc.column, big}}, -kInf, static_cast<double>(robot.end_by) - finish + big);
    }
  }

  // One robot: every pair is ordered one way or the other (the paper's disjunctive rows).
  std::vector<std::vector<int>> before(n, std::vector<int>(n, -1));  // y column for i < j
  if (robots == 1) {
    auto gap = [&](std::size_t i, std::size_t j) -> std::optional<double> {
      const TimeMs d = dist[problem.tasks[i].exit][problem.tasks[j].entry];
      if (d == kNoPath) return std::nullopt;
      return static_cast<double>(problem.tasks[i].duration + d);
    };
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const auto g_ij = gap(i, j), g_ji = gap(j, i);
        const bool ij = g_ij && lb[i] + *g_ij <= ub[j];
        const bool ji = g_ji && lb[j] + *g_ji <= ub[i];
        if (!ij && !ji) {
          outcome.proven_infeasible = true;
          return outcome;
        }
        if (ij && !ji) {
          m.row({{t[j], 1.0}, {t[i], -1.0}}, *g_ij, kInf);
        } else if (ji && !ij) {
          m.row({{t[i], 1.0}, {t[j], -1.0}}, *g_ji, kInf);
        } else {
          const int y = m.column(0.0, 1.0, 0.0, true);
          before[i][j] = y;
          const double m1 = ub[i] + *g_ij - lb[j];
          const double m2 = ub[j] + *g_ji - lb[i];
          m.row({{t[j], 1.0}, {t[i], -1.0}, {y, -m1}}, *g_ij - m1, kInf);
          m.row({{t[i], 1.0}, {t[j], -1.0}, {y, m2}}, *g_ji, kInf);
          if (arc_of[i][j] >= 0)
            m.row({{arcs[static_cast<std::size_t>(arc_of[i][j])].column, 1.0}, {y, -1.0}}, -kInf, 0.0);
          if (arc_of[j][i] >= 0)
            m.row({{arcs[static_cast<std::size_t>(arc_of[j][i])].column, 1.0}, {y, 1.0}}, -kInf, 1.0);
        }
      }
    }
  }

  // Several robots with pins or their own ends: a robot label carried along each route.
  std::vector<int> label(n, -1);
  const bool any_pin =
      std::any_of(problem.tasks.begin(), problem.tasks.end(), [](const Task& task) { return task.robot.has_value(); });
  if (robots > 1 && (any_pin || per_robot_ends)) {
    const double top = static_cast<double>(robots - 1);
    for (std::size_t i = 0; i < n; ++i) {
      const auto pin = ev.pinnedRobot(i);
      label[i] = pin ? m.column(static_cast<double>(*pin), static_cast<double>(*pin), 0.0, false)
                     : m.column(0.0, top, 0.0, false);
    }
    for (const Arc& arc : arcs) {
      const bool from_start = arc.from >= start_node && arc.from < end_node;
      const bool to_end = arc.to >= end_node;
      if (from_start || (to_end && per_robot_ends)) {
        const std::size_t i = from_start ? arc.to : arc.from;
        const double r = static_cast<double>(from_start ? arc.from - start_node : arc.to - end_node);
        m.row({{label[i], 1.0}, {arc.column, -r}}, 0.0, kInf);        // z_i >= r when used
        m.row({{label[i], 1.0}, {arc.column, top - r}}, -kInf, top);  // z_i <= r when used
      } else if (arc.to < n) {
        m.row({{label[arc.to], 1.0}, {label[arc.from], -1.0}, {arc.column, top}}, -kInf, top);
        m.row({{label[arc.from], 1.0}, {label[arc.to], -1.0}, {arc.column, top}}, -kInf, top);
      }
    }
  }

  // The warm start, in columns.
  std::vector<double> warm;
  double warm_cost = 0.0;
  if (warm_start && ev.totalCost(*warm_start) != kInfeasibleCost) {
    warm.assign(m.lower.size(), 0.0);
    bool complete = true;
    auto use_arc = [&](std::size_t from, std::size_t to) {
      auto it = std::find_if(arcs.begin(), arcs.end(), [&](const Arc& a) { return a.from == from && a.to == to; });
      if (it == arcs.end())
        complete = false;
      else
        warm[static_cast<std::size_t>(it->column)] = 1.0;
    };
    for (std::size_t r = 0; r < robots; ++r) {
      const Route& route = (*warm_start)[r];
      if (route.empty()) continue;
      const auto planned = ev.times(r, route);
      use_arc(start_node + r, route.front());
      for (std::size_t k = 0; k < route.size(); ++k) {
        warm[static_cast<std::size_t>(t[route[k]])] = static_cast<double>((*planned)[k].start);
        if (label[route[k]] >= 0) warm[static_cast<std::size_t>(label[route[k]])] = static_cast<double>(r);
        if (k + 1 < route.size()) use_arc(route[k], route[k + 1]);
        for (std::size_t l = k + 1; l < route.size(); ++l) {
          const std::size_t a = route[k], b = route[l];
          if (a < b && before[a][b] >= 0) warm[static_cast<std::size_t>(before[a][b])] = 1.0;
        }
      }
      use_arc(route.back(), per_robot_ends ? end_node + r : end_node);
    }
    if (complete) {
      for (std::size_t c = 0; c < warm.size(); ++c) warm_cost += warm[c] * m.cost[c];
    } else {
      warm.clear();
    }
  }

  std::lock_guard lock(cbc_mutex);
  OsiClpSolverInterface lp;
  m.rows.setDimensions(m.rows.getNumRows(), static_cast<int>(m.lower.size()));
  lp.loadProblem(m.rows, m.lower.data(), m.upper.data(), m.cost.data(), m.row_lower.data(), m.row_upper.data());
  for (std::size_t c = 0; c < m.integer.size(); ++c) {
    if (m.integer[c]) lp.setInteger(static_cast<int>(c));
  }
  lp.messageHandler()->setLogLevel(0);
  CbcModel model(lp);
  model.setLogLevel(0);
  model.messageHandler()->setLogLevel(0);
  model.setUseElapsedTime(true);
  model.setMaximumSeconds(std::max(0.01, deadline.remainingSeconds()));
  Watchdog watchdog(deadline);
  model.passInEventHandler(&watchdog);
  CglProbing probing;
  probing.setUsingObjective(1);
  CglGomory gomory;
  CglMixedIntegerRounding2 mir;
  CglFlowCover flow;
  CglKnapsackCover knapsack;
  CglClique clique;
  clique.setStarCliqueReport(false);
  clique.setRowCliqueReport(false);
  model.addCutGenerator(&probing, -1, "Probing");
  model.addCutGenerator(&gomory, -1, "Gomory");
  model.addCutGenerator(&mir, -1, "MixedIntegerRounding2");
  model.addCutGenerator(&flow, -1, "FlowCover");
  model.addCutGenerator(&knapsack, -1, "KnapsackCover");
  model.addCutGenerator(&clique, -1, "Clique");
  CbcRounding rounding(model);
  model.addHeuristic(&rounding);
  CbcHeuristicLocal local(model);
  model.addHeuristic(&local);
  if (!warm.empty()) model.setBestSolution(warm.data(), static_cast<int>(warm.size()), warm_cost, true);
  model.branchAndBound();

  const double* best = model.bestSolution();
  if (!best) {
    outcome.proven_infeasible = model.isProvenInfeasible();
    return outcome;
  }
  // Follow each robot's arcs from its start.
  std::vector<int> next(n + robots, -1);
  for (const Arc& arc : arcs) {
    if (best[arc.column] > 0.5 && arc.to < n) next[arc.from] = static_cast<int>(arc.to);
  }
  Routes routes(robots);
  std::size_t covered = 0;
  for (std::size_t r = 0; r < robots; ++r) {
    for (int k = next[start_node + r]; k >= 0 && covered <= n; k = next[static_cast<std::size_t>(k)]) {
      routes[r].push_back(static_cast<std::size_t>(k));
      ++covered;
    }
  }
  if (covered == n && ev.totalCost(routes) != kInfeasibleCost)
    outcome.routes = std::move(routes);
  else if (warm_start)
    outcome.routes = *warm_start;
  outcome.proven_optimal = model.isProvenOptimal() && outcome.routes.has_value();
  outcome.bound = model.getBestPossibleObjValue() + constant;
  if (outcome.proven_optimal) outcome.bound = std::min(*outcome.bound, ev.totalCost(*outcome.routes));
  return outcome;
}

}  // namespace cobot::scheduling::detail
