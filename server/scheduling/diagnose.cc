#include "server/scheduling/internal.h"

#include <algorithm>
#include <map>

namespace cobot::scheduling::detail {
namespace {

std::string windowText(const Task& task) {
  return std::string("[")
      .append(formatIso8601(task.window_start))
      .append(", ")
      .append(formatIso8601(task.window_end))
      .append("]");
}

}  // namespace

std::optional<Infeasible> precheck(const RouteEvaluator& ev) {
  const Problem& problem = ev.problem();
  const std::size_t n = ev.taskCount();
  for (std::size_t i = 0; i < n; ++i) {
    const Task& task = problem.tasks[i];
    // A paired task is tried with its partner: the pickup, then the delivery.
    const auto partner = ev.partner(i);
    std::vector<std::size_t> alone{i};
    if (partner) alone = ev.isPickup(i) ? std::vector{i, *partner} : std::vector{*partner, i};
    bool fits = false;
    for (std::size_t r = 0; r < ev.robotCount() && !fits; ++r)
      fits = ev.allowed(i, r) && ev.cost(r, alone) != kInfeasibleCost;
    if (fits) continue;
    Infeasible out;
    out.tasks = {task.id};
    if (partner) out.tasks.push_back(problem.tasks[*partner].id);
    out.proven = true;
    const bool load_fits = std::any_of(problem.robots.begin(), problem.robots.end(), [&](const Robot& r) {
      if (!r.capacity) return true;
      std::int64_t load = 0;
      for (std::size_t k : alone) {
        load += problem.tasks[k].demand;
        if (load < 0 || load > *r.capacity) return false;
      }
      return true;
    });
    if (!load_fits) {
      out.reason = taskName(task) + ": its load (demand " + std::to_string(task.demand) +
                   (partner ? ", with its pair" : "") + ") does not fit any robot's capacity";
      return out;
    }
    if (task.duration > task.window_end - task.window_start) {
      out.reason = taskName(task) + ": its window " + windowText(task) + " is shorter than its service time of " +
                   std::to_string(task.duration / kSecondMs) + " s";
      return out;
    }
    out.reason = taskName(task) + " cannot be done in its window " + windowText(task) +
                 (partner ? " even with only its pair" : " even alone") + ": no robot" +
                 (task.robot ? " ('" + *task.robot + "')" : std::string()) + " can reach it in time";
    return out;
  }

  // Tasks that must share one robot: a pair with neither order feasible.
  std::map<std::size_t, std::vector<std::size_t>> on_robot;
  for (std::size_t i = 0; i < n; ++i) {
    if (ev.partner(i)) continue;  // a pair is never alone with one other task
    if (ev.robotCount() == 1) {
      on_robot[0].push_back(i);
    } else if (auto r = ev.pinnedRobot(i)) {
      on_robot[*r].push_back(i);
    }
  }
  for (const auto& [r, tasks] : on_robot) {
    for (std::size_t a = 0; a < tasks.size(); ++a) {
      for (std::size_t b = a + 1; b < tasks.size(); ++b) {
        const std::size_t ab[] = {tasks[a], tasks[b]};
        const std::size_t ba[] = {tasks[b], tasks[a]};
        if (ev.cost(r, ab) != kInfeasibleCost || ev.cost(r, ba) != kInfeasibleCost) continue;
        std::size_t offending = tasks[b];
        std::size_t other = tasks[a];
        if (problem.new_task && problem.tasks[other].id == *problem.new_task) std::swap(offending, other);
        Infeasible out;
        out.tasks = {problem.tasks[offending].id, problem.tasks[other].id};
        out.proven = true;
        out.reason = taskName(problem.tasks[offending]) + " " + windowText(problem.tasks[offending]) + " and " +
                     taskName(problem.tasks[other]) + " " + windowText(problem.tasks[other]) + " conflict on robot '" +
                     problem.robots[r].id + "': neither order fits both windows";
        return out;
      }
    }
  }
  return std::nullopt;
}

Infeasible explain(const RouteEvaluator& ev, const Routes& routes, const std::vector<std::size_t>& unassigned) {
  const Problem& problem = ev.problem();
  std::size_t offending = unassigned.front();
  for (std::size_t i : unassigned) {
    if (problem.new_task && problem.tasks[i].id == *problem.new_task) offending = i;
  }
  const Task& o = problem.tasks[offending];
  Infeasible out;
  out.tasks = {o.id};
  std::string in_the_way;
  for (std::size_t r = 0; r < routes.size(); ++r) {
    if (!ev.allowed(offending, r)) continue;
    const auto planned = ev.times(r, routes[r]);
    if (!planned) continue;
    std::string ids;
    for (const PlannedTask& p : *planned) {
      if (p.end <= o.window_start || p.start >= o.window_end) continue;
      out.tasks.push_back(p.id);
      ids += (ids.empty() ? "" : ", ") + std::to_string(p.id);
    }
    if (!ids.empty()) {
      in_the_way += (in_the_way.empty() ? "" : "; ") + std::string("'") + problem.robots[r].id + "' is busy with task" +
                    (ids.find(',') == std::string::npos ? " " : "s ") + ids;
    }
  }
  out.reason = taskName(o) + " does not fit in its window " + windowText(o);
  out.reason += in_the_way.empty() ? ": no robot can take it in time" : ": " + in_the_way;
  if (unassigned.size() > 1) {
    out.reason += "; " + std::to_string(unassigned.size() - 1) + " more task(s) unplaced:";
    for (std::size_t i : unassigned) {
      if (i == offending) continue;
      out.reason.append(" ").append(std::to_string(problem.tasks[i].id));
      out.tasks.push_back(problem.tasks[i].id);
    }
  }
  return out;
}

}  // namespace cobot::scheduling::detail
