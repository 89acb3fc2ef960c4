#include "sim/scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace cobot::sim {
namespace {

// Parsing stops at the first problem; it travels as this exception inside this file only and
// leaves it as a ScenarioError value.
struct Bad {
  int line;
  std::string reason;
};

int lineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

[[noreturn]] void fail(const YAML::Node& at, std::string reason) { throw Bad{lineOf(at), std::move(reason)}; }

// A key as text (YAML also allows lists and maps as keys).
std::string keyOf(const YAML::Node& key) {
  if (!key.IsScalar()) fail(key, "a key must be a text");
  return key.Scalar();
}

// A map node whose keys are checked against what its reader knows.
class Fields {
 public:
  Fields(const YAML::Node& node, std::string what, std::set<std::string> known) : node_(node), what_(std::move(what)) {
    if (!node.IsMap()) fail(node, what_ + " must be a map");
    for (auto it = node.begin(); it != node.end(); ++it) {
      const auto key = keyOf(it->first);
      if (!known.contains(key)) fail(it->first, "unknown key '" + key + "' in " + what_);
    }
  }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node operator[](const std::string& key) const { return node_[key]; }
  const YAML::Node& node() const { return node_; }

  std::string text(const std::string& key) const {
    const YAML::Node n = node_[key];
    if (!n) fail(node_, what_ + " needs '" + key + "'");
    if (!n.IsScalar()) fail(n, "'" + key + "' in " + what_ + " must be text");
    return n.as<std::string>();
  }
  std::string text(const std::string& key, const std::string& fallback) const {
    return has(key) ? text(key) : fallback;
  }
  std::optional<std::string> optionalText(const std::string& key) const {
    return has(key) ? std::optional(text(key)) : std::nullopt;
  }
  double number(const std::string& key, double fallback) const {
    const YAML::Node n = node_[key];
    if (!n) return fallback;
    double value = 0;
    try {
      value = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, "'" + key + "' in " + what_ + " must be a number");
    }
    if (!std::isfinite(value)) fail(n, "'" + key + "' in " + what_ + " must be a finite number");
    return value;
  }
  int integer(const std::string& key, int fallback) const {
    const double value = number(key, fallback);
    if (value != std::floor(value) || value < std::numeric_limits<int>::min() ||
        value > std::numeric_limits<int>::max())
      fail(node_[key], "'" + key + "' in " + what_ + " must be a whole number");
    return static_cast<int>(value);
  }

 private:
  YAML::Node node_;
  std::string what_;
};

// Seconds as a bare number ("90", "2.5") or with units ("90s", "2m", "1m30s") from the start;
// with a leading '+' the same from `relative_base`, where that is allowed.
std::optional<TimeMs> parseSimTime(std::string text, std::optional<TimeMs> relative_base) {
  TimeMs base = 0;
  if (!text.empty() && text.front() == '+') {
    if (!relative_base) return std::nullopt;
    base = *relative_base;
    text.erase(0, 1);
  }
  if (text.empty() || text.front() == '-' || text.front() == '+') return std::nullopt;
  double seconds = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), seconds);
  if (ec == std::errc() && ptr == text.data() + text.size()) {
    // Beyond about 292 million years a time no longer fits in TimeMs.
    if (!std::isfinite(seconds) || seconds * 1000.0 >= 9.2e18) return std::nullopt;
    return addTimes(base, std::llround(seconds * 1000.0));
  }
  return parseTime("+" + text, base);  // the unit forms of common/time.h
}

TimeMs timeAt(const Fields& f, const std::string& key, std::optional<TimeMs> relative_base) {
  const YAML::Node n = f[key];
  if (!n) fail(f.node(), "'" + key + "' is missing");
  const std::string text = n.IsScalar() ? n.as<std::string>() : std::string();
  const auto t = parseSimTime(text, relative_base);
  if (!t)
    fail(n, "bad time '" + text + "' for '" + key + "' (seconds, \"90s\", \"1m30s\"" +
                (relative_base ? std::string(" or \"+5s\")") : std::string(")")));
  return *t;
}

Pose2 parsePose(const YAML::Node& n) {
  if (!n.IsSequence() || n.size() != 3) fail(n, "pose must be [x, y, theta]");
  Pose2 pose;
  try {
    pose = {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()};
  } catch (const YAML::Exception&) {
    fail(n, "pose must be three numbers");
  }
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta))
    fail(n, "pose must be three finite numbers");
  return pose;
}

// `t` + `d`, or a failure at `n` when that is past the end of time.
TimeMs later(TimeMs t, TimeMs d, const YAML::Node& n) {
  const auto sum = addTimes(t, d);
  if (!sum) fail(n, "time out of range");
  return *sum;
}

std::string robotOf(const YAML::Node& n, const std::string& what) {
  if (n.IsScalar()) return n.as<std::string>();
  return Fields(n, what, {"robot"}).text("robot");
}

BookTask parseBook(const YAML::Node& n, TimeMs at) {
  const Fields f(n, "book",
                 {"label", "type", "start", "destination", "object", "owner", "email", "message", "priority", "stops",
                  "window", "mode", "robot"});
  BookTask b;
  b.label = f.text("label");
  const auto type = parseTaskType(f.text("type"));
  if (!type) fail(f["type"], "unknown task type '" + f.text("type") + "'");
  b.task.type = *type;
  b.task.start_location = f.text("start", "");
  b.task.destination = f.text("destination", "");
  b.task.object = f.text("object", "");
  b.task.owner_name = f.text("owner", "");
  b.task.owner_email = f.text("email", "");
  b.task.message = f.text("message", "");
  b.task.priority = f.integer("priority", 1);
  if (f.has("stops")) {
    if (!f["stops"].IsSequence()) fail(f["stops"], "'stops' must be a list");
    for (const auto& s : f["stops"]) {
      const Fields stop(s, "stop", {"place", "action", "object"});
      TaskStop ts;
      ts.place = stop.text("place");
      const auto action = parseStopAction(stop.text("action"));
      if (!action) fail(stop["action"], "unknown stop action '" + stop.text("action") + "' (pickup or dropoff)");
      ts.action = *action;
      ts.object = stop.text("object", "");
      b.task.stops.push_back(std::move(ts));
    }
  }
  b.task.window_start = at;
  b.task.window_end = later(at, kHourMs, n);
  if (f.has("window")) {
    const Fields w(f["window"], "window", {"start", "end"});
    if (w.has("start")) b.task.window_start = timeAt(w, "start", at);
    b.task.window_end = w.has("end") ? timeAt(w, "end", at) : later(b.task.window_start, kHourMs, f["window"]);
    if (b.task.window_end <= b.task.window_start) fail(f["window"], "window ends before it starts");
  }
  const std::string mode = f.text("mode", "window");
  if (mode == "window") {
    b.mode = BookMode::Window;
  } else if (mode == "now") {
    b.mode = BookMode::Now;
  } else if (mode == "after_current" || mode == "after-current") {
    b.mode = BookMode::AfterCurrent;
  } else {
    fail(f["mode"], "unknown mode '" + mode + "' (window, now or after_current)");
  }
  b.robot = f.text("robot", "");
  if (b.mode != BookMode::Window && b.robot.empty()) fail(n, "mode '" + mode + "' needs a robot");
  return b;
}

Action parseAction(const std::string& kind, const YAML::Node& n, TimeMs at, const YAML::Node& key) {
  if (kind == "book") return parseBook(n, at);
  if (kind == "move") {
    const Fields f(n, kind, {"person", "place"});
    return MovePerson{f.text("person"), f.text("place")};
  }
  if (kind == "step_in_front") {
    const Fields f(n, kind, {"person", "robot"});
    return StepInFront{f.text("person"), f.text("robot")};
  }
  if (kind == "leave") {
    if (n.IsScalar()) return Leave{n.as<std::string>(), std::nullopt};
    const Fields f(n, kind, {"person", "place"});
    return Leave{f.text("person"), f.optionalText("place")};
  }
  if (kind == "say") {
    const Fields f(n, kind, {"robot", "person", "text"});
    return Say{f.text("robot"), f.text("person", "scenario"), f.text("text")};
  }
  if (kind == "press_speak") {
    if (n.IsScalar()) return PressSpeak{n.as<std::string>(), "scenario"};
    const Fields f(n, kind, {"robot", "person"});
    return PressSpeak{f.text("robot"), f.text("person", "scenario")};
  }
  if (kind == "stop_robot") return StopRobot{robotOf(n, kind)};
  if (kind == "restart_robot") return RestartRobot{robotOf(n, kind)};
  fail(key, "unknown action '" + kind + "'");
}

constexpr const char* kActionKinds[] = {"book", "move",        "step_in_front", "leave",
                                        "say",  "press_speak", "stop_robot",    "restart_robot"};

TimedAction parseTimedAction(const YAML::Node& n, TimeMs previous) {
  if (!n.IsMap()) fail(n, "an action must be a map with 'at' and one action");
  TimedAction out;
  out.line = lineOf(n);
  std::optional<std::pair<std::string, YAML::Node>> action;
  YAML::Node action_key;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const auto key = keyOf(it->first);
    if (key == "at") continue;
    if (action) fail(it->first, "one action per item: '" + action->first + "' and '" + key + "'");
    if (std::find(std::begin(kActionKinds), std::end(kActionKinds), key) == std::end(kActionKinds))
      fail(it->first, "unknown action '" + key + "'");
    action.emplace(key, it->second);
    action_key = it->first;
  }
  if (!n["at"]) fail(n, "action needs 'at'");
  if (!action) fail(n, "item has 'at' but no action");
  out.at = timeAt(Fields(n, "action", {"at", action->first}), "at", previous);
  out.action = parseAction(action->first, action->second, out.at, action_key);
  return out;
}

ExpectationItem parseExpectation(const YAML::Node& n, const std::set<std::string>& labels) {
  if (!n.IsMap() || n.size() != 1) fail(n, "an expectation is a map with one kind");
  const auto it = n.begin();
  const auto kind = keyOf(it->first);
  ExpectationItem out;
  out.line = lineOf(n);
  if (kind == "task_completes") {
    const Fields f(it->second, kind, {"label", "by"});
    TaskCompletes e{f.text("label"), timeAt(f, "by", std::nullopt)};
    if (!labels.contains(e.label)) fail(f["label"], "no task booked with label '" + e.label + "'");
    out.what = e;
  } else if (kind == "reply_contains") {
    const Fields f(it->second, kind, {"robot", "phrase", "by"});
    ReplyContains e{f.text("robot"), f.text("phrase"), std::nullopt};
    if (f.has("by")) e.by = timeAt(f, "by", std::nullopt);
    out.what = e;
  } else if (kind == "reaches_place") {
    const Fields f(it->second, kind, {"robot", "place", "by", "within"});
    ReachesPlace e{f.text("robot"), f.text("place"), timeAt(f, "by", std::nullopt), f.number("within", 0.5)};
    if (!(e.within > 0.0)) fail(f["within"], "'within' must be positive");
    out.what = e;
  } else {
    fail(it->first, "unknown expectation '" + kind + "' (task_completes, reply_contains, reaches_place)");
  }
  return out;
}

Scenario parseRoot(const YAML::Node& root) {
  // An empty file has no line of its own: the first.
  if (!root.IsMap()) throw Bad{std::max(1, lineOf(root)), "a scenario file is a map"};
  const Fields f(root, "scenario", {"name", "description", "seed", "duration", "people", "actions", "expect"});
  Scenario s;
  s.name = f.text("name", "");
  s.description = f.text("description", "");
  if (f.has("seed")) {
    try {
      s.seed = f["seed"].as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      fail(f["seed"], "'seed' must be a non-negative integer");
    }
  }
  if (f.has("duration")) s.duration = timeAt(f, "duration", std::nullopt);
  const auto list = [&](const std::string& key) {
    const YAML::Node n = f[key];
    if (n && !n.IsSequence()) fail(n, "'" + key + "' must be a list");
    return n ? n : YAML::Node(YAML::NodeType::Sequence);
  };
  std::set<std::string> person_ids;
  for (const auto& p : list("people")) {
    const Fields pf(p, "person", {"id", "place", "pose", "speed", "radius"});
    ScenarioPerson person;
    person.line = lineOf(p);
    person.id = pf.text("id");
    if (!person_ids.insert(person.id).second) fail(p, "person '" + person.id + "' appears twice");
    person.place = pf.optionalText("place");
    if (pf.has("pose")) person.pose = parsePose(pf["pose"]);
    if (person.place.has_value() == person.pose.has_value())
      fail(p, "person '" + person.id + "' needs a place or a pose");
    person.speed = pf.number("speed", person.speed);
    person.radius = pf.number("radius", person.radius);
    if (!(person.speed > 0.0) || !(person.radius > 0.0)) fail(p, "speed and radius must be positive");
    s.people.push_back(std::move(person));
  }
  TimeMs previous = 0;
  std::set<std::string> labels;
  for (const auto& a : list("actions")) {
    s.actions.push_back(parseTimedAction(a, previous));
    previous = s.actions.back().at;
    if (const auto* b = std::get_if<BookTask>(&s.actions.back().action); b && !labels.insert(b->label).second)
      fail(a, "task label '" + b->label + "' is used twice");
  }
  for (const auto& e : list("expect")) s.expectations.push_back(parseExpectation(e, labels));
  return s;
}

void addPlace(std::vector<ScenarioError>& errors, const Map& map, std::string_view source, int line,
              const std::string& place, std::string_view what) {
  if (!place.empty() && !map.findPlace(place))
    errors.push_back({std::string(source), line, "unknown place '" + place + "' in " + std::string(what)});
}

}  // namespace

std::string_view toString(BookMode mode) {
  switch (mode) {
    case BookMode::Window: return "window";
    case BookMode::Now: return "now";
    case BookMode::AfterCurrent: return "after_current";
  }
  return "window";
}

std::string ScenarioError::message() const {
  return line > 0 ? source + ":" + std::to_string(line) + ": " + reason : source + ": " + reason;
}

TimeMs Scenario::endTime() const {
  if (duration) return *duration;
  TimeMs end = 0;
  for (const auto& a : actions) end = std::max(end, a.at);
  for (const auto& e : expectations)
    std::visit(
        [&](const auto& x) {
          if constexpr (std::is_same_v<std::decay_t<decltype(x)>, ReplyContains>) {
            if (x.by) end = std::max(end, *x.by);
          } else {
            end = std::max(end, x.by);
          }
        },
        e.what);
  return end;
}

ScenarioResult parseScenario(std::string_view yaml, std::string_view source) {
  try {
    return parseRoot(YAML::Load(std::string(yaml)));
  } catch (const Bad& bad) {
    return ScenarioError{std::string(source), bad.line, bad.reason};
  } catch (const YAML::Exception& e) {
    return ScenarioError{std::string(source), e.mark.line >= 0 ? e.mark.line + 1 : 0, e.msg};
  }
}

ScenarioResult loadScenario(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return ScenarioError{path.string(), 0, "cannot read the file"};
  std::stringstream text;
  text << in.rdbuf();
  return parseScenario(text.str(), path.string());
}

std::vector<ScenarioError> checkPlaces(const Scenario& s, const Map& map, std::string_view source) {
  std::vector<ScenarioError> errors;
  for (const auto& p : s.people)
    if (p.place) addPlace(errors, map, source, p.line, *p.place, "people");
  for (const auto& a : s.actions) {
    if (const auto* m = std::get_if<MovePerson>(&a.action)) addPlace(errors, map, source, a.line, m->place, "move");
    if (const auto* l = std::get_if<Leave>(&a.action); l && l->place)
      addPlace(errors, map, source, a.line, *l->place, "leave");
    if (const auto* b = std::get_if<BookTask>(&a.action))
      for (const auto& place : placesOf(b->task)) addPlace(errors, map, source, a.line, place, "book");
  }
  for (const auto& e : s.expectations)
    if (const auto* r = std::get_if<ReachesPlace>(&e.what))
      addPlace(errors, map, source, e.line, r->place, "reaches_place");
  return errors;
}

std::string formatSimTime(TimeMs t) {
  std::string out;
  if (t < 0) {
    out = "-";
    t = -t;
  }
  const TimeMs minutes = t / kMinuteMs, ms = t % kMinuteMs;
  if (minutes > 0) out += std::to_string(minutes) + "m";
  if (ms > 0 || minutes == 0) {
    out += std::to_string(ms / 1000);
    if (ms % 1000) {
      char frac[8];
      std::snprintf(frac, sizeof frac, ".%03d", static_cast<int>(ms % 1000));
      std::string f(frac);
      while (f.back() == '0') f.pop_back();
      out += f;
    }
    out += "s";
  }
  return out;
}

}  // namespace cobot::sim
