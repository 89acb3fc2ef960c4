// Seeded random and mutated files (tests/fuzz/text_mutator.h) through every loader of the
// project, from a file in a temporary folder as the programs read them: the server's
// configuration (loadServerConfig, then initialRobots on the shipped map, as cobot-server does),
// the launcher's fleet file (loadFleet, which loads the map it names), the users file
// (loadUsers), simulator scenarios (loadScenario, then checkPlaces on the shipped map, as
// cobot-sim does), the YAML map (loadMap), the vector map (loadVectorMap) and the scheduling
// problem (parseProblem, as `cobotctl solve` reads it). Each input must give a value or the
// loader's own error, whose message names the file and a line (or the problem's field); never
// another exception, a crash or a hang (a watchdog aborts with the input's name after 20 s). A
// value must keep what the loader promises (finite numbers, strict UTF-8 where the text is
// stored or written as JSON). The shipped files must still load. COBOT_FUZZ_SCALE=N runs N
// times as many inputs (a benchmark). yaml-cpp parses about 10 kB per millisecond here: 1,500
// inputs per YAML format and 3,000 of the others take about 20 s of CPU.
#include "common/config.h"
#include "common/map.h"
#include "common/utf8.h"
#include "deploy/launcher/fleet.h"
#include "server/config.h"
#include "server/scheduling/problem_json.h"
#include "server/store/users_file.h"
#include "sim/scenario/scenario.h"
#include "tests/fuzz/text_mutator.h"
#include "tests/testing/process.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

namespace cobot {
namespace {

namespace fs = std::filesystem;
using fuzz::TextSyntax;
using Steady = std::chrono::steady_clock;

const fs::path kSource = COBOT_SOURCE_DIR;

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeFile(const fs::path& path, const std::string& text) {
  // A new file each time: truncating one makes ext4 write the old blocks out first (slow).
  std::error_code ec;
  fs::remove(path, ec);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::size_t scale() {
  const char* s = std::getenv("COBOT_FUZZ_SCALE");
  const long n = s ? std::atol(s) : 1;
  return n > 0 ? static_cast<std::size_t>(n) : 1;
}

// ---- the watchdog: a hang or a crash names the input -----------------------------------------

// What is being loaded right now, for the watchdog and the crash handler (fixed buffers: the
// handler may only write).
struct Current {
  std::atomic<std::int64_t> started_ms{0};  // 0: nothing running
  char what[512] = {};
};
Current g_current;

std::int64_t steadyMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(Steady::now().time_since_epoch()).count();
}

void onCrash(int sig) {
  const char head[] = "\nloader_fuzz_test: fatal signal while loading ";
  [[maybe_unused]] auto r1 = ::write(2, head, sizeof head - 1);
  [[maybe_unused]] auto r2 = ::write(2, g_current.what, std::strlen(g_current.what));
  [[maybe_unused]] auto r3 = ::write(2, "\n", 1);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

class Watchdog {
 public:
  explicit Watchdog(std::chrono::milliseconds limit) : limit_(limit), thread_([this] { run(); }) {
    for (int sig : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, onCrash);
  }
  ~Watchdog() {
    stop_ = true;
    thread_.join();
  }

 private:
  void run() {
    while (!stop_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      const auto started = g_current.started_ms.load();
      if (started != 0 && steadyMs() - started > limit_.count()) {
        std::fprintf(stderr, "\nloader_fuzz_test: no answer after %lld ms while loading %s\n",
                     static_cast<long long>(limit_.count()), g_current.what);
        std::abort();
      }
    }
  }
  std::chrono::milliseconds limit_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// ---- one format ------------------------------------------------------------------------------

struct Outcome {
  bool loaded = false;  // a value (else the loader's own error)
  std::string message;  // the error's message
  std::string broken;   // a promise the returned value breaks ("" if none)
};

struct Format {
  std::string name;
  TextSyntax syntax = TextSyntax::Yaml;
  std::vector<fs::path> shipped;  // the seeds; each must load as it is
  // How often each seed is mutated relative to the others (default: equally often). The shipped
  // floor (43 kB, 300 walls) takes ten times as long to parse, and thirty to copy as a tree.
  std::vector<std::size_t> weights;
  std::size_t inputs = 0;  // at scale 1
  std::uint64_t seed = 0;
  // Loads `file` (which holds the input). Throws only what the loader lets through.
  std::function<Outcome(const fs::path& file)> load;
  // Whether an error message names the file and a line, or a field.
  std::function<bool(const std::string& message, const fs::path& file)> names_where;
};

bool finite(double v) { return std::isfinite(v); }
bool finite(const Pose2& p) { return finite(p.x) && finite(p.y) && finite(p.theta); }

// "<file>:<line>" at the start of a message, as every YAML loader writes it.
bool namesFileAndLine(const std::string& message, const fs::path& file) {
  const std::string prefix = file.string() + ":";
  if (message.rfind(prefix, 0) != 0) return false;
  const std::string rest = message.substr(prefix.size());
  return !rest.empty() && std::isdigit(static_cast<unsigned char>(rest[0]));
}

struct Tally {
  std::size_t loaded = 0, refused = 0;
};

// Runs one input; returns a failure description, or "" when the loader behaved.
std::string check(const Format& f, const fs::path& file, Tally& tally) {
  Outcome outcome;
  try {
    outcome = f.load(file);
  } catch (const std::exception& e) {
    return std::string("threw an exception that is not the loader's error: ") + typeid(e).name() + ": " + e.what();
  } catch (...) {
    return "threw something that is not a std::exception";
  }
  if (outcome.loaded) {
    ++tally.loaded;
    return outcome.broken.empty() ? "" : "loaded a value that breaks a promise: " + outcome.broken;
  }
  ++tally.refused;
  if (outcome.message.empty()) return "an error with an empty message";
  if (!f.names_where(outcome.message, file))
    return "an error that names no line or field: " + outcome.message.substr(0, 300);
  return "";
}

std::string printable(const std::string& text, std::size_t max = 400) {
  std::string out;
  for (char c : text.substr(0, max)) {
    const auto u = static_cast<unsigned char>(c);
    if (u == '\n')
      out += "\\n";
    else if (u < 0x20 || u >= 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", u);
      out += b;
    } else
      out += c;
  }
  return text.size() > max ? out + "... (" + std::to_string(text.size()) + " bytes)" : out;
}

// A small floor in the map format, with the start places of the shipped fleet: most map and
// fleet inputs are mutations of it, which parse ten times as fast as the shipped floor.
const char* const kSmallMap = R"(name: small
units: metres
clearance: 0.35
walls:
  - [0, 5, 0.45, 5]
  - chain: [[0, 0], [10, 0], [10, 8], [0, 8]]
    closed: true
places:
  - id: "7405"
    name: Meeting room 7405
    kind: meeting_room
    aliases: [the meeting room]
    occupant: Manuela Veloso
    pose: [5, 3.8, -90]
  - id: lobby
    name: Lobby
    kind: lobby
    pose: [2, 6, 0]
  - {id: elevator, name: Elevator, kind: elevator, pose: [8, 6, 90]}
  - {id: "7447", name: Kitchen, aliases: [the kitchen], kind: kitchen, pose: [5, 6.5, 0]}
)";

class LoaderFuzz : public ::testing::Test {
 protected:
  LoaderFuzz() : dir_("cobot-loader-fuzz") {
    // A fleet file names its map relatively (../maps/office_floor.yaml): the same layout here,
    // with the small floor in its place (the shipped fleet loads from deploy/ with the real one).
    fs::create_directories(dir_.path() / "maps");
    fs::create_directories(dir_.path() / "fleet");
    writeFile(dir_.path() / "maps/office_floor.yaml", kSmallMap);
    auto loaded = loadMap(kSource / "deploy/maps/office_floor.yaml");
    map_ = std::get<Map>(std::move(loaded));
  }

  // The shipped files load; then `inputs * scale()` seeded inputs and the named cases.
  void fuzz(const Format& f, const std::vector<std::pair<std::string, std::string>>& named = {}) {
    const fs::path file = dir_.path() / (f.name == "fleet" ? "fleet/input.yaml" : f.name + ".input");
    Tally tally;
    for (const auto& shipped : f.shipped) {
      const std::string failure = check(f, shipped, tally);
      ASSERT_EQ(failure, "") << shipped;
      ASSERT_EQ(tally.refused, 0u) << "the shipped " << shipped << " is refused";
    }
    std::vector<std::string> seeds;
    for (std::size_t k = 0; k < f.shipped.size(); ++k)
      for (std::size_t w = 0; w < (k < f.weights.size() ? f.weights[k] : 1); ++w)
        seeds.push_back(readFile(f.shipped[k]));
    const auto run = [&](const std::string& label, const std::string& text) {
      writeFile(file, text);
      std::snprintf(g_current.what, sizeof g_current.what, "%s (kept in %s)", label.c_str(), file.c_str());
      g_current.started_ms = steadyMs();
      const std::string failure = check(f, file, tally);
      g_current.started_ms = 0;
      return failure;
    };
    for (const auto& [name, text] : named) {
      const std::string failure = run(f.name + " case '" + name + "'", text);
      ASSERT_EQ(failure, "") << f.name << " case '" << name << "': " << printable(text);
    }
    fuzz::TextMutator mutator(seeds, f.syntax, f.seed);
    const std::size_t n = f.inputs * scale();
    std::size_t failures = 0;
    const auto started = Steady::now();
    std::pair<double, std::size_t> slowest{0.0, 0};
    double making = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto made = Steady::now();
      const std::string text = mutator.input(i);
      const auto begin = Steady::now();
      making += std::chrono::duration<double>(begin - made).count();
      const std::string failure =
          run(f.name + " input #" + std::to_string(i) + " (seed " + std::to_string(f.seed) + ")", text);
      slowest = std::max(slowest, {std::chrono::duration<double, std::milli>(Steady::now() - begin).count(), i});
      if (failure.empty()) continue;
      ADD_FAILURE() << f.name << " input #" << i << ": " << failure << "\n  input: " << printable(text);
      if (++failures >= 5) break;
    }
    const double seconds = std::chrono::duration<double>(Steady::now() - started).count();
    std::printf("%-14s %6zu inputs: %6zu loaded, %6zu refused, %.1f s (%.1f s making them; slowest: #%zu, %.0f ms)\n",
                f.name.c_str(), n, tally.loaded - f.shipped.size(), tally.refused, seconds, making, slowest.second,
                slowest.first);
    // A fuzzer that never gets past the parser, or never gets refused, tests little.
    EXPECT_GT(tally.refused, n / 4) << f.name;
    EXPECT_GT(tally.loaded - f.shipped.size(), n / 100) << f.name << ": hardly any mutated input loads";
  }

  testing::TempDir dir_;
  Map map_;
  Watchdog watchdog_{std::chrono::seconds(20)};
};

TEST_F(LoaderFuzz, ServerConfig) {
  Format f;
  f.name = "server_config";
  f.shipped = {kSource / "deploy/server.yaml"};
  f.inputs = 1500;
  f.seed = 101;
  f.load = [&](const fs::path& file) {
    Outcome o;
    try {
      const server::ServerConfig config = server::loadServerConfig(file);
      const auto robots = server::initialRobots(config, map_);
      o.loaded = true;
      if (!finite(config.travel.speed) || !(config.travel.speed > 0))
        o.broken = "speed " + std::to_string(config.travel.speed);
      if (!finite(config.travel.clearance) || config.travel.clearance < 0)
        o.broken = "clearance " + std::to_string(config.travel.clearance);
      if (config.service.booking_budget.count() <= 0 || config.service.replan_budget.count() <= 0)
        o.broken = "a budget that is not positive";
      for (const auto& r : robots)
        if (!finite(r.pose)) o.broken = "robot '" + r.id + "' starts at a pose that is not finite";
      for (const auto& r : config.robots)
        if (!isValidUtf8(r.id)) o.broken = "robot id that is not UTF-8";
      if (!isValidUtf8(config.service.server_name)) o.broken = "server name that is not UTF-8";
    } catch (const ConfigError& e) {
      o.message = e.what();
    }
    return o;
  };
  // initialRobots names the robot, not a line: the robot's id is its field.
  f.names_where = [](const std::string& m, const fs::path& file) {
    return namesFileAndLine(m, file) || m.rfind("robot '", 0) == 0 || m == file.string() + ": cannot open";
  };
  fuzz(f, {{"nan speed", "server:\n  speed: .nan\n"},
           {"infinite clearance", "server:\n  clearance: .inf\n"},
           {"nan start pose", "server:\n  robots:\n    - id: r\n      pose: {x: .nan, y: 1}\n"},
           {"key that is a list", "server:\n  [a, b]: 1\n"},
           {"key that is a map", "{a: 1}: 2\n"},
           {"negative budget", "server:\n  booking_budget_ms: -1\n"}});
}

TEST_F(LoaderFuzz, FleetFile) {
  Format f;
  f.name = "fleet";
  f.shipped = {kSource / "deploy/fleet/office.yaml"};
  f.inputs = 1500;
  f.seed = 202;
  const deploy::FleetDefaults defaults{
      .domain = 17, .data_root = dir_.path(), .map = dir_.path() / "maps/office_floor.yaml"};
  f.load = [defaults](const fs::path& file) {
    Outcome o;
    try {
      const deploy::Fleet fleet = deploy::loadFleet(file, defaults);
      o.loaded = true;
      if (fleet.sim && !finite(fleet.sim->rate)) o.broken = "a simulator rate that is not finite";
    } catch (const ConfigError& e) {
      o.message = e.what();
    }
    return o;
  };
  f.names_where = namesFileAndLine;
  fuzz(f, {{"infinite rate", "sim: {rate: .inf}\nrobots: [{id: a, start: lobby}]\n"},
           {"key that is a list", "? [a, b]\n: 1\n"},
           {"robots key that is a map", "robots:\n  - {id: a, start: lobby, {x: 1}: 2}\n"}});
}

TEST_F(LoaderFuzz, UsersFile) {
  Format f;
  f.name = "users";
  f.shipped = {kSource / "deploy/users.yaml"};
  f.inputs = 1500;
  f.seed = 303;
  f.load = [](const fs::path& file) {
    Outcome o;
    try {
      const auto users = store::loadUsers(file);
      o.loaded = true;
      // Names and addresses go into the database and out as JSON (cobotctl users --json).
      for (const auto& u : users)
        if (!isValidUtf8(u.user.name) || !isValidUtf8(u.user.email)) o.broken = "a name or address that is not UTF-8";
    } catch (const ConfigError& e) {
      o.message = e.what();
    }
    return o;
  };
  f.names_where = namesFileAndLine;
  fuzz(f, {{"name not UTF-8", "users:\n  - {name: \"A\\xc0\\xafB\", email: a@b.org}\n"},
           {"surrogate in the address", "users:\n  - {name: Ann, email: \"a\\ud800@b.org\"}\n"},
           {"key that is a list", "users:\n  - {[a]: 1, name: Ann, email: a@b.org}\n"}});
}

TEST_F(LoaderFuzz, Scenario) {
  Format f;
  f.name = "scenario";
  f.shipped = {kSource / "deploy/demo.yaml"};
  for (const auto& entry : fs::directory_iterator(kSource / "sim/scenarios"))
    if (entry.path().extension() == ".yaml") f.shipped.push_back(entry.path());
  std::sort(f.shipped.begin(), f.shipped.end());
  f.inputs = 1500;
  f.seed = 404;
  f.load = [&](const fs::path& file) {
    Outcome o;
    const auto result = sim::loadScenario(file);
    if (const auto* error = std::get_if<sim::ScenarioError>(&result)) {
      o.message = error->reason.empty() ? "" : error->message();
      return o;
    }
    const auto& s = std::get<sim::Scenario>(result);
    (void)sim::checkPlaces(s, map_, file.string());
    (void)s.endTime();
    o.loaded = true;
    for (const auto& p : s.people)
      if ((p.pose && !finite(*p.pose)) || !finite(p.speed) || !finite(p.radius))
        o.broken = "person '" + p.id + "' with a number that is not finite";
    for (const auto& e : s.expectations)
      if (const auto* r = std::get_if<sim::ReachesPlace>(&e.what); r && !finite(r->within))
        o.broken = "'within' that is not finite";
    return o;
  };
  f.names_where = namesFileAndLine;
  fuzz(f,
       {{"nan pose", "people:\n  - {id: a, pose: [.nan, 1, 0]}\n"},
        {"infinite speed", "people:\n  - {id: a, place: lobby, speed: .inf}\n"},
        {"huge priority",
         "actions:\n  - at: 0\n    book: {label: a, type: GoToLocation, destination: lobby, priority: 1e300}\n"},
        {"nan priority",
         "actions:\n  - at: 0\n    book: {label: a, type: GoToLocation, destination: lobby, priority: .nan}\n"},
        {"time past the end of time",
         "actions:\n  - at: 9223372036854775\n    book: {label: a, type: GoToLocation, destination: lobby}\n"},
        {"relative time overflowing", "actions:\n  - at: 9e15\n    stop_robot: r\n  - at: +9e15\n    stop_robot: r\n"},
        {"huge seconds", "duration: 1e300\n"},
        {"key that is a list", "[a]: 1\n"}});
}

TEST_F(LoaderFuzz, Map) {
  Format f;
  f.name = "map";
  f.shipped = {kSource / "deploy/maps/office_floor.yaml"};
  // A small map too (the format's example), so that many inputs get to the places' checks fast.
  const fs::path small = dir_.path() / "small_map.yaml";
  writeFile(small, kSmallMap);
  f.shipped.push_back(small);
  f.weights = {1, 29};
  f.inputs = 1500;
  f.seed = 505;
  f.load = [](const fs::path& file) {
    Outcome o;
    const auto result = loadMap(file);
    if (const auto* error = std::get_if<MapError>(&result)) {
      o.message = error->reason.empty() ? "" : error->message();
      return o;
    }
    const Map& map = std::get<Map>(result);
    o.loaded = true;
    for (const auto& w : map.walls())
      if (!finite(w.a.x()) || !finite(w.a.y()) || !finite(w.b.x()) || !finite(w.b.y()))
        o.broken = "a wall that is not finite";
    // Place names go out in replies and as JSON (cobotctl places --json).
    std::vector<std::string> texts{map.name()};
    for (const auto& p : map.places()) {
      if (!finite(p.pose)) o.broken = "place '" + p.id + "' at a pose that is not finite";
      texts.insert(texts.end(), {p.id, p.name, p.occupant});
      texts.insert(texts.end(), p.aliases.begin(), p.aliases.end());
      if (!map.findPlace(p.id)) o.broken = "place '" + p.id + "' is not found by its id";
    }
    for (const auto& t : texts)
      if (!isValidUtf8(t)) o.broken = "a name that is not UTF-8";
    return o;
  };
  f.names_where = namesFileAndLine;
  fuzz(f,
       {{"place id not UTF-8",
         "name: m\nwalls: [[0, 0, 1, 0]]\nplaces:\n  - {id: \"\\xff\", name: x, kind: office, pose: [5, 5, 0]}\n"},
        {"wall at the end of the doubles",
         "name: m\nwalls: [[-1.7e308, 0, 1.7e308, 0]]\nplaces:\n  - {id: a, name: x, kind: office, pose: [5, 5, 0]}\n"},
        {"key that is a list", "name: m\n[a]: 1\nwalls: []\nplaces: []\n"}});
}

TEST_F(LoaderFuzz, VectorMap) {
  // No vector map is shipped (the GHC4 one is outside the repository): a small one in its format.
  const fs::path seed = dir_.path() / "vector_map.txt";
  std::string text;
  for (int i = 0; i < 40; ++i)
    text += std::to_string(i * 0.5) + "," + std::to_string(i % 7) + ", " + std::to_string(i * 0.5 + 1.25) + " ,-" +
            std::to_string(i) + "\n";
  writeFile(seed, text + "\n  0,0,3,4  \r\n");
  Format f;
  f.name = "vector_map";
  f.syntax = TextSyntax::Plain;
  f.shipped = {seed};
  f.inputs = 3000;
  f.seed = 606;
  f.load = [](const fs::path& file) {
    Outcome o;
    const auto result = loadVectorMap(file);
    if (const auto* error = std::get_if<MapError>(&result)) {
      o.message = error->reason.empty() ? "" : error->message();
      return o;
    }
    o.loaded = true;
    for (const auto& w : std::get<Map>(result).walls())
      if (!finite(w.a.x()) || !finite(w.a.y()) || !finite(w.b.x()) || !finite(w.b.y()))
        o.broken = "a wall that is not finite";
    return o;
  };
  // An empty file is refused as a whole ("has no walls"): the file is its place.
  f.names_where = [](const std::string& m, const fs::path& file) {
    return namesFileAndLine(m, file) || m == file.string() + ": the vector map has no walls";
  };
  fuzz(f, {{"empty", ""}, {"infinity", "0,0,inf,1\n"}, {"overflowing number", "0,0,1e400,1\n"}});
}

TEST_F(LoaderFuzz, SchedulingProblem) {
  Format f;
  f.name = "problem";
  f.syntax = TextSyntax::Json;
  for (const auto& entry : fs::directory_iterator(kSource / "server/scheduling/examples"))
    if (entry.path().extension() == ".json") f.shipped.push_back(entry.path());
  std::sort(f.shipped.begin(), f.shipped.end());
  f.inputs = 3000;
  f.seed = 707;
  f.load = [](const fs::path& file) {
    Outcome o;
    auto parsed = scheduling::parseProblem(readFile(file));
    if (const auto* invalid = std::get_if<scheduling::Invalid>(&parsed)) {
      o.message = invalid->field.empty() || invalid->reason.empty() ? "" : invalid->message();
      return o;
    }
    o.loaded = true;
    return o;
  };
  // Errors name the field ("tasks[2].window: ..."), or "(file)" for the file as a whole.
  f.names_where = [](const std::string& m, const fs::path&) {
    return m.find(": ") != std::string::npos && m.find(": ") > 0;
  };
  fuzz(f, {{"number overflowing a double", R"({"travel": [[0]], "robots": [], "now": 1e400})"},
           {"integer overflowing 64 bits", R"({"travel": [[123456789012345678901234567890]], "robots": []})"},
           {"window at the end of time", R"({"travel": [[0]], "robots": [{"id": "r", "location": 0}],
              "tasks": [{"id": 1, "entry": 0, "exit": 0, "duration": 9223372036854775807,
                         "window": [-9223372036854775808, 9223372036854775807]}]})"},
           {"typed task at the end of time", R"({"travel": [[0, 9223372036854775807], [9223372036854775807, 0]],
              "robots": [{"id": "r", "location": 0}],
              "tasks": [{"id": 1, "type": "DeliverObject", "from": 1, "to": 0, "window": [0, 1]}]})"},
           {"deep nesting", fuzz::deepNesting(100'000, TextSyntax::Json)}});
}

}  // namespace
}  // namespace cobot
