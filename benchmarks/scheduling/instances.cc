#include "benchmarks/scheduling/instances.h"

#include "common/text.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace cobot::scheduling::bench {
namespace {

struct Node {
  double x = 0, y = 0, demand = 0, ready = 0, due = 0, service = 0;
  long pickup = 0, delivery = 0;  // Li & Lim only
};

TimeMs scaled(double t) { return static_cast<TimeMs>(std::ceil(t * kScale - 1e-6)); }

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  return out;
}

std::string lower(std::string_view s) { return asciiLower(s); }

// Depot = node 0: every robot starts there and returns by its due time; each other node is
// a task (id = its index) served inside [ready, due] (service may end after due).
Instance build(std::string name, std::string family, const std::vector<Node>& nodes, std::size_t vehicles,
               std::int64_t capacity) {
  Instance out;
  out.name = std::move(name);
  out.family = std::move(family);
  Problem& p = out.problem;
  const std::size_t n = nodes.size();
  p.travel.ms.assign(n, std::vector<TimeMs>(n, 0));
  for (std::size_t a = 0; a < n; ++a) {
    out.points.emplace_back(nodes[a].x, nodes[a].y);
    for (std::size_t b = 0; b < n; ++b) {
      p.travel.ms[a][b] = scaled(std::hypot(nodes[a].x - nodes[b].x, nodes[a].y - nodes[b].y));
    }
  }
  for (std::size_t v = 0; v < vehicles; ++v) {
    Robot r{std::string("v").append(std::to_string(v + 1)), 0, 0, Location{0}, scaled(nodes[0].due)};
    r.capacity = capacity;
    p.robots.push_back(std::move(r));
  }
  for (std::size_t i = 1; i < n; ++i) {
    Task t;
    t.id = static_cast<TaskId>(i);
    t.entry = t.exit = i;
    t.duration = scaled(nodes[i].service);
    t.window_start = scaled(nodes[i].ready);
    t.window_end = scaled(nodes[i].due) + t.duration;
    t.demand = std::llround(nodes[i].demand);
    p.tasks.push_back(std::move(t));
    if (nodes[i].demand > 0 && nodes[i].delivery > 0) p.pairs.push_back({static_cast<TaskId>(i), nodes[i].delivery});
  }
  p.objective = vehiclesThenDistance();
  return out;
}

}  // namespace

std::filesystem::path dataDir() {
  if (const char* dir = std::getenv("COBOT_DATA_DIR")) return dir;
  return std::filesystem::path(COBOT_SOURCE_DIR) / ".." / "shared" / "data";
}

Objective vehiclesThenDistance() { return {0.0, 1.0 / kScale, 1e4}; }

std::optional<Instance> loadSolomon(const std::filesystem::path& dir, const std::string& name) {
  std::ifstream in(dir / "solomon" / (name + ".txt"));
  if (!in) return std::nullopt;
  std::string line;
  std::getline(in, line);
  std::int64_t capacity = 0;
  if (std::sscanf(line.c_str(), "# VEHICLE_CAPACITY %ld", &capacity) != 1)
    throw std::runtime_error(name + ": no capacity line");
  std::getline(in, line);  // column header
  std::vector<Node> nodes;
  for (double no, x, y, demand, ready, due, service; in >> no >> x >> y >> demand >> ready >> due >> service;) {
    nodes.push_back({x, y, demand, ready, due, service, 0, 0});
  }
  if (nodes.size() < 2) throw std::runtime_error(name + ": no customers");
  Instance out = build(name, "Solomon", nodes, 25, capacity);
  std::ifstream table(dir / "solomon" / "bkv.csv");
  for (std::getline(table, line); std::getline(table, line);) {
    const auto cells = splitCsv(line);
    if (cells.size() >= 7 && lower(cells[0]) == name && cells[6] == "heuristic") {
      out.bks_vehicles = std::stoi(cells[3]);
      out.bks_distance = std::stod(cells[4]);
    }
  }
  return out;
}

std::optional<Instance> loadLiLim(const std::filesystem::path& dir, const std::string& name) {
  std::ifstream in(dir / "lilim" / (name + ".txt"));
  if (!in) return std::nullopt;
  std::size_t vehicles = 0;
  std::int64_t capacity = 0;
  double speed = 0;
  if (!(in >> vehicles >> capacity >> speed)) throw std::runtime_error(name + ": no header line");
  std::vector<Node> nodes;
  Node node;
  for (long index; in >> index >> node.x >> node.y >> node.demand >> node.ready >> node.due >> node.service >>
                   node.pickup >> node.delivery;) {
    if (index != static_cast<long>(nodes.size())) throw std::runtime_error(name + ": nodes out of order");
    nodes.push_back(node);
  }
  Instance out = build(name, "Li & Lim", nodes, vehicles, capacity);
  std::ifstream table(dir / "lilim" / "bks_lilim100.csv");
  std::string line, url;
  for (std::getline(table, line); std::getline(table, line);) {
    const auto cells = splitCsv(line);
    if (cells.size() >= 9 && cells[2] == name) {
      out.bks_vehicles = std::stoi(cells[4]);
      out.bks_distance = std::stod(cells[5]);
      url = cells[8];
    }
  }
  const std::string file = url.substr(url.find_last_of('/') + 1);
  std::ifstream solution(dir / "lilim" / "bks_solutions" / file);
  while (std::getline(solution, line)) {
    if (line.rfind("Route", 0) != 0) continue;
    std::stringstream ids(line.substr(line.find(':') + 1));
    std::vector<TaskId> route;
    for (TaskId id; ids >> id;) route.push_back(id);
    out.bks_routes.push_back(std::move(route));
  }
  return out;
}

RouteTotals totals(const Instance& instance, const Schedule& schedule) {
  RouteTotals out;
  const auto& pts = instance.points;
  auto dist = [&](std::size_t a, std::size_t b) {
    return std::hypot(pts[a].first - pts[b].first, pts[a].second - pts[b].second);
  };
  for (const RobotPlan& plan : schedule.robots) {
    if (plan.tasks.empty()) continue;
    ++out.vehicles;
    std::size_t here = 0;
    for (const PlannedTask& t : plan.tasks) {
      const auto at = static_cast<std::size_t>(t.id);
      out.distance += dist(here, at);
      here = at;
    }
    out.distance += dist(here, 0);
  }
  return out;
}

std::optional<Schedule> timeRoutes(const Instance& instance, const std::vector<std::vector<TaskId>>& routes) {
  const Problem& p = instance.problem;
  if (routes.size() > p.robots.size()) return std::nullopt;
  std::unordered_map<TaskId, const Task*> by_id;
  for (const Task& t : p.tasks) by_id[t.id] = &t;
  Schedule out;
  for (std::size_t r = 0; r < p.robots.size(); ++r) {
    RobotPlan plan{p.robots[r].id, {}};
    if (r < routes.size()) {
      TimeMs t = p.robots[r].available_at;
      Location here = p.robots[r].location;
      for (TaskId id : routes[r]) {
        const auto it = by_id.find(id);
        if (it == by_id.end()) return std::nullopt;
        const Task& task = *it->second;
        const TimeMs start = std::max(t + p.travel(here, task.entry), task.window_start);
        t = start + task.duration;
        here = task.exit;
        plan.tasks.push_back({id, start, t});
      }
    }
    out.robots.push_back(std::move(plan));
  }
  return out;
}

}  // namespace cobot::scheduling::bench
