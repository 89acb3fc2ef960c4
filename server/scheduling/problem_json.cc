#include "server/scheduling/problem_json.h"

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <set>

namespace cobot::scheduling {
namespace {

using nlohmann::json;

// Thrown inside the parser only, turned into an Invalid at its boundary.
struct FieldFailure {
  std::string field;
  std::string reason;
};

[[noreturn]] void fail(const std::string& field, const std::string& reason) { throw FieldFailure{field, reason}; }

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

void onlyKeys(const json& object, const std::string& path, std::initializer_list<std::string_view> keys) {
  if (!object.is_object()) fail(path.empty() ? "(file)" : path, "expected an object");
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (std::string_view k : keys) known = known || key == k;
    if (!known) fail(join(path, key.empty() ? "\"\"" : key), "unknown key");
  }
}

TimeMs timeAt(const json& value, const std::string& field) {
  if (!value.is_number_integer()) fail(field, "expected a time in integer ms");
  return value.get<TimeMs>();
}

double numberAt(const json& value, const std::string& field) {
  if (!value.is_number()) fail(field, "expected a number");
  return value.get<double>();
}

std::int64_t integerAt(const json& value, const std::string& field) {
  if (!value.is_number_integer()) fail(field, "expected an integer");
  return value.get<std::int64_t>();
}

std::string stringAt(const json& value, const std::string& field) {
  if (!value.is_string()) fail(field, "expected a string");
  return value.get<std::string>();
}

class Parser {
 public:
  explicit Parser(const ServiceTimes& service) : service_(service) {}

  ProblemFile parse(const json& root) {
    onlyKeys(root, "",
             {"now", "locations", "travel", "service", "robots", "tasks", "pairs", "objective", "new_task", "options"});
    ProblemFile file;
    Problem& p = file.problem;
    if (root.contains("now")) p.now = timeAt(root["now"], "now");
    if (root.contains("locations")) {
      const json& names = root["locations"];
      if (!names.is_array()) fail("locations", "expected an array of names");
      for (std::size_t i = 0; i < names.size(); ++i)
        file.locations.push_back(stringAt(names[i], index("locations", i)));
    }
    names_ = &file.locations;
    travel(root, p);
    if (!file.locations.empty() && file.locations.size() != p.travel.size()) {
      fail("locations",
           std::to_string(file.locations.size()) + " names for " + std::to_string(p.travel.size()) + " matrix rows");
    }
    if (root.contains("service")) service(root["service"]);
    if (!root.contains("robots") || !root["robots"].is_array()) fail("robots", "expected an array of robots");
    for (std::size_t r = 0; r < root["robots"].size(); ++r)
      p.robots.push_back(robot(root["robots"][r], index("robots", r)));
    if (root.contains("tasks")) {
      if (!root["tasks"].is_array()) fail("tasks", "expected an array of tasks");
      for (std::size_t i = 0; i < root["tasks"].size(); ++i)
        p.tasks.push_back(task(root["tasks"][i], index("tasks", i), p));
    }
    if (root.contains("pairs")) {
      if (!root["pairs"].is_array()) fail("pairs", "expected an array of {\"pickup\": id, \"delivery\": id}");
      for (std::size_t k = 0; k < root["pairs"].size(); ++k)
        p.pairs.push_back(pair(root["pairs"][k], index("pairs", k)));
    }
    if (root.contains("objective")) p.objective = objective(root["objective"]);
    if (root.contains("new_task")) {
      if (!root["new_task"].is_number_integer()) fail("new_task", "expected a task id");
      p.new_task = root["new_task"].get<TaskId>();
    }
    if (root.contains("options")) file.options = options(root["options"]);
    return file;
  }

 private:
  void travel(const json& root, Problem& p) {
    if (!root.contains("travel") || !root["travel"].is_array())
      fail("travel", "expected a square matrix of ms (null: no path)");
    const json& rows = root["travel"];
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (!rows[i].is_array() || rows[i].size() != rows.size())
        fail(index("travel", i), "expected a row of " + std::to_string(rows.size()) + " entries");
      std::vector<TimeMs> row;
      for (std::size_t j = 0; j < rows.size(); ++j) {
        const json& v = rows[i][j];
        const std::string field = index(index("travel", i), j);
        row.push_back(v.is_null() ? kNoPath : timeAt(v, field));
        if (row.back() < 0) fail(field, "negative travel time");
      }
      p.travel.ms.push_back(std::move(row));
    }
    if (p.travel.size() == 0) fail("travel", "the matrix is empty");
    matrix_size_ = p.travel.size();
  }

  Location location(const json& value, const std::string& field) const {
    if (value.is_string()) {
      for (std::size_t i = 0; i < names_->size(); ++i) {
        if ((*names_)[i] == value.get<std::string>()) return i;
      }
      fail(field, "unknown location '" + value.get<std::string>() + "'");
    }
    if (!value.is_number_unsigned() && !(value.is_number_integer() && value.get<std::int64_t>() >= 0)) {
      fail(field, "expected a location index or name");
    }
    const std::size_t i = value.get<std::size_t>();
    if (i >= matrix_size_) fail(field, "no location " + std::to_string(i));
    return i;
  }

  void service(const json& s) {
    onlyKeys(s, "service", {"ask", "load", "unload", "speak", "telepresence", "telepresence_fills_window"});
    for (auto [key, target] : {std::pair{"ask", &service_.ask},
                               {"load", &service_.load},
                               {"unload", &service_.unload},
                               {"speak", &service_.speak},
                               {"telepresence", &service_.telepresence}}) {
      if (!s.contains(key)) continue;
      *target = timeAt(s[key], join("service", key));
      if (*target < 0) fail(join("service", key), "negative");
    }
    if (s.contains("telepresence_fills_window")) {
      if (!s["telepresence_fills_window"].is_boolean())
        fail("service.telepresence_fills_window", "expected true or false");
      service_.telepresence_fills_window = s["telepresence_fills_window"].get<bool>();
    }
  }

  Robot robot(const json& r, const std::string& path) {
    onlyKeys(r, path, {"id", "location", "available_at", "end_location", "end_by", "capacity"});
    Robot out;
    if (!r.contains("id")) fail(join(path, "id"), "missing");
    out.id = stringAt(r["id"], join(path, "id"));
    if (!r.contains("location")) fail(join(path, "location"), "missing");
    out.location = location(r["location"], join(path, "location"));
    if (r.contains("available_at")) out.available_at = timeAt(r["available_at"], join(path, "available_at"));
    if (r.contains("end_location") && !r["end_location"].is_null())
      out.end_location = location(r["end_location"], join(path, "end_location"));
    if (r.contains("end_by") && !r["end_by"].is_null()) out.end_by = timeAt(r["end_by"], join(path, "end_by"));
    if (r.contains("capacity") && !r["capacity"].is_null())
      out.capacity = integerAt(r["capacity"], join(path, "capacity"));
    return out;
  }

  PickupDelivery pair(const json& j, const std::string& path) {
    onlyKeys(j, path, {"pickup", "delivery"});
    PickupDelivery out;
    for (auto [key, target] : {std::pair{"pickup", &out.pickup}, {"delivery", &out.delivery}}) {
      if (!j.contains(key) || !j[key].is_number_integer()) fail(join(path, key), "expected a task id");
      *target = j[key].get<TaskId>();
    }
    return out;
  }

  Task task(const json& t, const std::string& path, const Problem& p) {
    onlyKeys(t, path,
             {"id", "type", "entry", "exit", "duration", "from", "to", "stops", "window", "priority", "robot", "first",
              "stop_order", "demand"});
    Task out;
    if (!t.contains("id") || !t["id"].is_number_integer()) fail(join(path, "id"), "expected an integer task id");
    out.id = t["id"].get<TaskId>();
    const json& window = t.contains("window") ? t["window"] : json();
    if (!window.is_array() || window.size() != 2) fail(join(path, "window"), "expected [start, end] in ms");
    out.window_start = timeAt(window[0], join(path, "window") + "[0]");
    out.window_end = timeAt(window[1], join(path, "window") + "[1]");
    if (t.contains("priority")) out.priority = numberAt(t["priority"], join(path, "priority"));
    if (t.contains("demand")) out.demand = integerAt(t["demand"], join(path, "demand"));
    if (t.contains("robot") && !t["robot"].is_null()) out.robot = stringAt(t["robot"], join(path, "robot"));
    if (t.contains("first")) {
      if (!t["first"].is_boolean()) fail(join(path, "first"), "expected true or false");
      out.first = t["first"].get<bool>();
    }
    if (t.contains("type")) {
      typed(t, path, p, out);
    } else {
      for (const char* key : {"entry", "exit", "duration"}) {
        if (!t.contains(key)) fail(join(path, key), "missing (or give a \"type\")");
      }
      out.entry = location(t["entry"], join(path, "entry"));
      out.exit = location(t["exit"], join(path, "exit"));
      out.duration = timeAt(t["duration"], join(path, "duration"));
      if (t.contains("stop_order")) {
        if (!t["stop_order"].is_array()) fail(join(path, "stop_order"), "expected an array of stop indices");
        for (const json& k : t["stop_order"]) {
          if (!k.is_number_unsigned()) fail(join(path, "stop_order"), "expected an array of stop indices");
          out.stop_order.push_back(k.get<std::size_t>());
        }
      }
    }
    return out;
  }

  void typed(const json& t, const std::string& path, const Problem& p, Task& out) {
    const auto type = parseTaskType(stringAt(t["type"], join(path, "type")));
    if (!type) fail(join(path, "type"), "unknown task type '" + t["type"].get<std::string>() + "'");
    for (const char* key : {"entry", "exit", "duration", "stop_order"}) {
      if (t.contains(key)) fail(join(path, key), "not with a \"type\": the block is computed");
    }
    TaskShape shape;
    shape.type = *type;
    shape.window_start = out.window_start;
    shape.window_end = out.window_end;
    if (*type == TaskType::MultiObjectDeliver) {
      if (!t.contains("stops") || !t["stops"].is_array() || t["stops"].empty())
        fail(join(path, "stops"), "expected an array of stops");
      for (std::size_t k = 0; k < t["stops"].size(); ++k) {
        const json& s = t["stops"][k];
        const std::string at = index(join(path, "stops"), k);
        onlyKeys(s, at, {"place", "action", "object"});
        Stop stop;
        if (!s.contains("place")) fail(join(at, "place"), "missing");
        stop.place = location(s["place"], join(at, "place"));
        const auto action = parseStopAction(s.contains("action") ? stringAt(s["action"], join(at, "action")) : "");
        if (!action) fail(join(at, "action"), "expected \"pickup\" or \"dropoff\"");
        stop.action = *action;
        if (s.contains("object")) stop.object = stringAt(s["object"], join(at, "object"));
        shape.stops.push_back(std::move(stop));
      }
    } else {
      if (!t.contains("to")) fail(join(path, "to"), "missing");
      shape.destination = location(t["to"], join(path, "to"));
      if (t.contains("from")) shape.pickup = location(t["from"], join(path, "from"));
    }
    const TravelMatrix& matrix = p.travel;
    const auto travel = [&matrix](Location a, Location b) -> std::optional<TimeMs> {
      return matrix.reachable(a, b) ? std::optional<TimeMs>(matrix(a, b)) : std::nullopt;
    };
    auto block = makeBlock(shape, service_, travel);
    if (auto* why = std::get_if<std::string>(&block)) fail(join(path, "type"), *why);
    const Block& b = std::get<Block>(block);
    out.entry = b.entry;
    out.exit = b.exit;
    out.duration = b.duration;
    out.stop_order = b.order;
  }

  Objective objective(const json& o) {
    if (o.is_string()) {
      if (o == "cobot") return Objective::cobot();
      if (o == "vehicles-then-distance") return Objective::vehiclesThenDistance();
      fail("objective", "expected \"cobot\", \"vehicles-then-distance\" or {delay, travel, vehicle}");
    }
    onlyKeys(o, "objective", {"delay", "travel", "vehicle"});
    Objective out{0.0, 0.0, 0.0};
    if (o.contains("delay")) out.delay = numberAt(o["delay"], "objective.delay");
    if (o.contains("travel")) out.travel = numberAt(o["travel"], "objective.travel");
    if (o.contains("vehicle")) out.vehicle = numberAt(o["vehicle"], "objective.vehicle");
    return out;
  }

  SolveOptions options(const json& o) {
    onlyKeys(o, "options", {"solver", "budget_ms", "seed", "max_iterations", "offer_budget_ms", "offer_candidates"});
    SolveOptions out;
    if (o.contains("solver")) {
      const auto kind = parseSolverKind(stringAt(o["solver"], "options.solver"));
      if (!kind) fail("options.solver", "expected auto, heuristic, mip, brute-force or dp");
      out.solver = *kind;
    }
    if (o.contains("budget_ms")) {
      const TimeMs budget = timeAt(o["budget_ms"], "options.budget_ms");
      if (budget <= 0) fail("options.budget_ms", "must be positive");
      out.budget = std::chrono::milliseconds(budget);
    }
    if (o.contains("seed")) {
      if (!o["seed"].is_number_unsigned()) fail("options.seed", "expected a non-negative integer");
      out.seed = o["seed"].get<std::uint64_t>();
    }
    if (o.contains("max_iterations")) {
      if (!o["max_iterations"].is_number_unsigned()) fail("options.max_iterations", "expected a non-negative integer");
      out.max_iterations = o["max_iterations"].get<std::size_t>();
    }
    if (o.contains("offer_budget_ms")) {
      const TimeMs budget = timeAt(o["offer_budget_ms"], "options.offer_budget_ms");
      if (budget < 0) fail("options.offer_budget_ms", "must not be negative");
      out.offer_budget = std::chrono::milliseconds(budget);
    }
    if (o.contains("offer_candidates")) {
      if (!o["offer_candidates"].is_number_unsigned())
        fail("options.offer_candidates", "expected a non-negative integer");
      out.offer_candidates = o["offer_candidates"].get<std::size_t>();
    }
    return out;
  }

  ServiceTimes service_;
  std::size_t matrix_size_ = 0;
  const std::vector<std::string>* names_ = nullptr;
};

}  // namespace

std::variant<ProblemFile, Invalid> parseProblem(std::string_view text, const ServiceTimes& service) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e400
    return Invalid{"(file)", std::string("not JSON: ") + e.what()};
  }
  try {
    Parser parser(service);
    ProblemFile file = parser.parse(root);
    if (auto invalid = validateProblem(file.problem)) return *invalid;
    return file;
  } catch (const FieldFailure& f) {
    return Invalid{f.field, f.reason};
  }
}

json problemToJson(const Problem& p) {
  json out;
  out["now"] = p.now;
  json travel = json::array();
  for (const auto& row : p.travel.ms) {
    json r = json::array();
    for (TimeMs v : row) r.push_back(v == kNoPath ? json() : json(v));
    travel.push_back(std::move(r));
  }
  out["travel"] = std::move(travel);
  out["robots"] = json::array();
  for (const Robot& r : p.robots) {
    json j{{"id", r.id}, {"location", r.location}, {"available_at", r.available_at}};
    if (r.end_location) j["end_location"] = *r.end_location;
    if (r.end_by != std::numeric_limits<TimeMs>::max()) j["end_by"] = r.end_by;
    if (r.capacity) j["capacity"] = *r.capacity;
    out["robots"].push_back(std::move(j));
  }
  out["tasks"] = json::array();
  for (const Task& t : p.tasks) {
    json j{{"id", t.id},
           {"entry", t.entry},
           {"exit", t.exit},
           {"duration", t.duration},
           {"window", {t.window_start, t.window_end}},
           {"priority", t.priority}};
    if (t.robot) j["robot"] = *t.robot;
    if (t.first) j["first"] = true;
    if (!t.stop_order.empty()) j["stop_order"] = t.stop_order;
    if (t.demand != 0) j["demand"] = t.demand;
    out["tasks"].push_back(std::move(j));
  }
  if (!p.pairs.empty()) {
    out["pairs"] = json::array();
    for (const PickupDelivery& pair : p.pairs)
      out["pairs"].push_back({{"pickup", pair.pickup}, {"delivery", pair.delivery}});
  }
  out["objective"] = {{"delay", p.objective.delay}, {"travel", p.objective.travel}, {"vehicle", p.objective.vehicle}};
  if (p.new_task) out["new_task"] = *p.new_task;
  return out;
}

json resultToJson(const SolveResult& result) {
  json out;
  if (const auto* s = std::get_if<Solution>(&result)) {
    out["status"] = "solved";
    out["solver"] = s->solver;
    out["objective"] = s->objective;
    out["proven_optimal"] = s->proven_optimal;
    out["gap"] = s->gap ? json(*s->gap) : json();
    out["elapsed_ms"] = s->elapsed_ms;
    out["robots"] = json::array();
    for (const RobotPlan& plan : s->schedule.robots) {
      json tasks = json::array();
      for (const PlannedTask& t : plan.tasks) {
        tasks.push_back({{"id", t.id}, {"start", t.start}, {"end", t.end}, {"start_iso", formatIso8601(t.start)}});
      }
      out["robots"].push_back({{"id", plan.robot}, {"tasks", std::move(tasks)}});
    }
  } else if (const auto* i = std::get_if<Infeasible>(&result)) {
    out["status"] = "infeasible";
    out["reason"] = i->reason;
    out["tasks"] = i->tasks;
    out["earliest_start"] = i->earliest_start ? json(*i->earliest_start) : json();
    if (i->earliest_start) out["earliest_start_iso"] = formatIso8601(*i->earliest_start);
    out["earliest_proven"] = i->earliest_proven;
    out["no_offer"] = i->no_offer.empty() ? json() : json(i->no_offer);
    out["proven"] = i->proven;
    out["solver"] = i->solver;
    out["elapsed_ms"] = i->elapsed_ms;
  } else {
    const auto& invalid = std::get<Invalid>(result);
    out["status"] = "invalid";
    out["field"] = invalid.field;
    out["reason"] = invalid.reason;
  }
  return out;
}

json solveProblemFile(std::string_view text) {
  auto parsed = parseProblem(text);
  if (auto* invalid = std::get_if<Invalid>(&parsed)) return resultToJson(*invalid);
  const ProblemFile& file = std::get<ProblemFile>(parsed);
  json out = resultToJson(solve(file.problem, file.options));
  // Carry the stop orders the core chose for MultiObjectDeliver tasks into the answer.
  if (out["status"] == "solved") {
    for (json& robot : out["robots"]) {
      for (json& t : robot["tasks"]) {
        const auto k = findTask(file.problem, t["id"].get<TaskId>());
        if (k && !file.problem.tasks[*k].stop_order.empty()) t["stop_order"] = file.problem.tasks[*k].stop_order;
      }
    }
  }
  return out;
}

}  // namespace cobot::scheduling
