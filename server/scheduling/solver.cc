#include "server/scheduling/solver.h"

#include "server/scheduling/internal.h"

#include <algorithm>
#include <cmath>

namespace cobot::scheduling {
namespace {

using detail::Deadline;
using detail::RouteEvaluator;
using detail::Routes;
using detail::SteadyClock;

double millisSince(SteadyClock::time_point start) {
  return std::chrono::duration<double, std::milli>(SteadyClock::now() - start).count();
}

Deadline deadlineOf(const SolveOptions& options, SteadyClock::time_point start) {
  return {start + options.budget, options.stop};
}

std::optional<Routes> previousRoutes(const RouteEvaluator& ev, const SolveOptions& options) {
  if (!options.previous) return std::nullopt;
  std::vector<std::size_t> missing;
  return ev.routesOf(*options.previous, missing);
}

Solution solution(const RouteEvaluator& ev, const Routes& routes, std::string solver, SteadyClock::time_point start) {
  Solution out;
  out.schedule = ev.schedule(routes);
  out.objective = ev.totalCost(routes);
  out.solver = std::move(solver);
  out.elapsed_ms = millisSince(start);
  return out;
}

SolveResult finish(Infeasible infeasible, std::string_view solver, SteadyClock::time_point start) {
  infeasible.solver = solver;
  infeasible.elapsed_ms = millisSince(start);
  return infeasible;
}

// Sizes CBC proved optimal well inside a second or two here (SCHEDULING.md).
bool mipFits(std::size_t robots, std::size_t tasks) {
  switch (robots) {
    case 1: return tasks <= 22;
    case 2: return tasks <= 9;
    case 3: return tasks <= 8;
    default: return tasks <= 4;
  }
}

class HeuristicSolver final : public Solver {
 public:
  std::string_view name() const override { return "heuristic"; }
  SolveResult solve(const Problem& problem, const SolveOptions& options) const override {
    const auto start = SteadyClock::now();
    const RouteEvaluator ev(problem);
    if (auto proven = detail::precheck(ev)) return finish(std::move(*proven), name(), start);
    const auto previous = previousRoutes(ev, options);
    const auto found = detail::runHeuristic(ev, options, deadlineOf(options, start), previous ? &*previous : nullptr);
    if (!found.unassigned.empty()) return finish(detail::explain(ev, found.routes, found.unassigned), name(), start);
    return solution(ev, found.routes, std::string(name()), start);
  }
};

class MipSolver final : public Solver {
 public:
  std::string_view name() const override { return "mip"; }
  SolveResult solve(const Problem& problem, const SolveOptions& options) const override {
    const auto start = SteadyClock::now();
    const RouteEvaluator ev(problem);
    if (auto proven = detail::precheck(ev)) return finish(std::move(*proven), name(), start);
    // What the model lacks (loads, pairs) the heuristic does with the whole budget.
    if (detail::mipUnsupported(problem)) return HeuristicSolver().solve(problem, options);
    const Deadline deadline = deadlineOf(options, start);
    // The warm start gets a fifth of the budget; it usually converges much sooner.
    const Deadline warm_deadline{start + options.budget / 5, options.stop};
    const auto previous = previousRoutes(ev, options);
    const auto warm = detail::runHeuristic(ev, options, warm_deadline, previous ? &*previous : nullptr);
    const bool warm_ok = warm.unassigned.empty();
    const auto mip = detail::solveMip(ev, warm_ok ? &warm.routes : nullptr, deadline);
    if (!mip.routes && warm_ok) return solution(ev, warm.routes, "heuristic", start);
    if (!mip.routes) {
      // No schedule: explain with what the heuristic could place.
      Infeasible out = detail::explain(ev, warm.routes, warm.unassigned);
      out.proven = mip.proven_infeasible;
      return finish(std::move(out), name(), start);
    }
    Solution out = solution(ev, *mip.routes, std::string(name()), start);
    out.proven_optimal = mip.proven_optimal;
    if (mip.bound) {
      const double gap = (out.objective - *mip.bound) / std::max(std::abs(out.objective), 1e-9);
      out.gap = std::max(0.0, gap);
    }
    return out;
  }
};

class BruteForceSolver final : public Solver {
 public:
  std::string_view name() const override { return "brute-force"; }
  SolveResult solve(const Problem& problem, const SolveOptions& options) const override {
    const auto start = SteadyClock::now();
    if (problem.tasks.size() > detail::kBruteForceMaxTasks) {
      return Invalid{"tasks", "brute force handles at most " + std::to_string(detail::kBruteForceMaxTasks) + " tasks"};
    }
    if (problem.robots.size() > detail::kBruteForceMaxRobots) {
      return Invalid{"robots",
                     "brute force handles at most " + std::to_string(detail::kBruteForceMaxRobots) + " robots"};
    }
    const RouteEvaluator ev(problem);
    if (auto proven = detail::precheck(ev)) return finish(std::move(*proven), name(), start);
    // Within the budget (and the stop flag): cut short, an answer is not proven.
    const Deadline deadline = deadlineOf(options, start);
    const auto found = detail::exhaustive(ev, false, &deadline);
    if (!found.routes) {
      Infeasible out;
      out.reason = found.complete ? "no assignment and order of the tasks fits every window"
                                  : "no schedule found within the budget";
      out.proven = found.complete;
      if (problem.new_task) out.tasks.push_back(*problem.new_task);  // the offending task first
      for (const Task& task : problem.tasks)
        if (task.id != problem.new_task) out.tasks.push_back(task.id);
      return finish(std::move(out), name(), start);
    }
    Solution out = solution(ev, *found.routes, std::string(name()), start);
    out.proven_optimal = found.complete;
    if (found.complete) out.gap = 0.0;
    return out;
  }
};

class DpSolver final : public Solver {
 public:
  std::string_view name() const override { return "dp"; }
  SolveResult solve(const Problem& problem, const SolveOptions& options) const override {
    const auto start = SteadyClock::now();
    if (problem.robots.size() != 1) return Invalid{"robots", "the dynamic program plans exactly one robot"};
    if (problem.tasks.size() > detail::kSingleRobotMaxTasks)
      return Invalid{"tasks",
                     "the dynamic program handles at most " + std::to_string(detail::kSingleRobotMaxTasks) + " tasks"};
    const RouteEvaluator ev(problem);
    if (auto proven = detail::precheck(ev)) return finish(std::move(*proven), name(), start);
    // The heuristic's schedule is the incumbent that cuts the search; a tenth of the budget.
    const auto previous = previousRoutes(ev, options);
    const auto warm =
        detail::runHeuristic(ev, options, {start + options.budget / 10, options.stop}, previous ? &*previous : nullptr);
    const bool warm_ok = warm.unassigned.empty();
    const auto exact =
        detail::solveSingleRobot(ev, warm_ok ? warm.cost : detail::kInfeasibleCost, deadlineOf(options, start));
    if (!exact) {  // gave up: the incumbent, unproven
      if (warm_ok) return solution(ev, warm.routes, "heuristic", start);
      return finish(detail::explain(ev, warm.routes, warm.unassigned), name(), start);
    }
    if (!*exact && !warm_ok) {
      Infeasible out = detail::explain(ev, warm.routes, warm.unassigned);
      out.proven = true;
      return finish(std::move(out), name(), start);
    }
    Solution out = solution(ev, *exact ? Routes{**exact} : warm.routes, std::string(name()), start);
    out.proven_optimal = true;
    out.gap = 0.0;
    return out;
  }
};

class AutoSolver final : public Solver {
 public:
  std::string_view name() const override { return "auto"; }
  SolveResult solve(const Problem& problem, const SolveOptions& options) const override {
    // One robot: the dynamic program with half the budget; what it cannot prove in time goes
    // on as below with the rest.
    if (problem.robots.size() == 1 && problem.tasks.size() <= detail::kSingleRobotMaxTasks &&
        options.budget >= std::chrono::milliseconds(100)) {
      SolveOptions half = options;
      half.budget = options.budget / 2;
      SolveResult dp = DpSolver().solve(problem, half);
      const auto* s = std::get_if<Solution>(&dp);
      const auto* i = std::get_if<Infeasible>(&dp);
      if ((s && s->proven_optimal) || (i && i->proven) || std::holds_alternative<Invalid>(dp)) return dp;
      half.budget = options.budget - options.budget / 2;
      return rest(problem, half);
    }
    return rest(problem, options);
  }

 private:
  static SolveResult rest(const Problem& problem, const SolveOptions& options) {
    const bool exact = mipFits(problem.robots.size(), problem.tasks.size()) &&
                       options.budget >= std::chrono::milliseconds(100) && !detail::mipUnsupported(problem);
    if (exact) return MipSolver().solve(problem, options);
    return HeuristicSolver().solve(problem, options);
  }
};

}  // namespace

std::string_view toString(SolverKind kind) {
  switch (kind) {
    case SolverKind::Auto: return "auto";
    case SolverKind::Heuristic: return "heuristic";
    case SolverKind::Mip: return "mip";
    case SolverKind::BruteForce: return "brute-force";
    case SolverKind::Dp: return "dp";
  }
  return "?";
}

std::optional<SolverKind> parseSolverKind(std::string_view text) {
  for (SolverKind kind :
       {SolverKind::Auto, SolverKind::Heuristic, SolverKind::Mip, SolverKind::BruteForce, SolverKind::Dp}) {
    if (text == toString(kind)) return kind;
  }
  return std::nullopt;
}

std::unique_ptr<Solver> makeSolver(SolverKind kind) {
  switch (kind) {
    case SolverKind::Heuristic: return std::make_unique<HeuristicSolver>();
    case SolverKind::Mip: return std::make_unique<MipSolver>();
    case SolverKind::BruteForce: return std::make_unique<BruteForceSolver>();
    case SolverKind::Dp: return std::make_unique<DpSolver>();
    case SolverKind::Auto: break;
  }
  return std::make_unique<AutoSolver>();
}

SolveResult solve(const Problem& problem, const SolveOptions& options) {
  if (auto invalid = validateProblem(problem)) return *invalid;
  SolveResult result = makeSolver(options.solver)->solve(problem, options);
  if (auto* infeasible = std::get_if<Infeasible>(&result))
    detail::offerStart(problem, options.previous ? &*options.previous : nullptr, options, *infeasible);
  return result;
}

namespace {

// insertTask() without the offer.
SolveResult insertOrSolve(const Problem& problem, const Schedule& current, const SolveOptions& options,
                          SteadyClock::time_point start) {
  const RouteEvaluator ev(problem);
  std::vector<std::size_t> missing;
  Routes routes = ev.routesOf(current, missing);
  if (detail::insertMissing(ev, routes, missing)) return solution(ev, routes, "insertion", start);

  if (auto proven = detail::precheck(ev)) return finish(std::move(*proven), "insertion", start);
  std::vector<std::size_t> dropped;
  const Routes kept = ev.routesOf(current, dropped);
  const auto found = detail::runHeuristic(ev, options, deadlineOf(options, start), &kept);
  if (found.unassigned.empty()) return solution(ev, found.routes, "heuristic", start);
  // Small enough: the exact search decides, so that a refusal is proven and a start offered
  // after an exact check is booked when asked for (a budget of its own).
  Infeasible out = detail::explain(ev, found.routes, found.unassigned);
  if (const auto exact = detail::solveExactly(ev, false, deadlineOf(options, SteadyClock::now()))) {
    if (exact->routes) {
      Solution s = solution(ev, *exact->routes, exact->solver, start);
      s.proven_optimal = exact->optimal;
      if (exact->optimal) s.gap = 0.0;
      return s;
    }
    out.proven = true;
    return finish(std::move(out), exact->solver, start);
  }
  return finish(std::move(out), "heuristic", start);
}

}  // namespace

SolveResult insertTask(const Problem& problem, const Schedule& current, TaskId new_task, const SolveOptions& options) {
  if (auto invalid = validateProblem(problem)) return *invalid;
  if (!findTask(problem, new_task)) return Invalid{"new_task", "no task with id " + std::to_string(new_task)};
  Problem focused = problem;
  focused.new_task = new_task;
  SolveResult result = insertOrSolve(focused, current, options, SteadyClock::now());
  if (auto* infeasible = std::get_if<Infeasible>(&result)) detail::offerStart(focused, &current, options, *infeasible);
  return result;
}

}  // namespace cobot::scheduling
