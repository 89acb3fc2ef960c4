#include "common/map.h"

#include "common/text.h"
#include "common/utf8.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

namespace cobot {
namespace {

std::string lowerTrimmed(std::string_view text) {
  const std::string out = asciiLower(text);
  const auto b = out.find_first_not_of(" \t");
  const auto e = out.find_last_not_of(" \t.?!");
  return b == std::string::npos ? std::string() : out.substr(b, e - b + 1);
}

std::string_view stripPrefix(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix ? s.substr(prefix.size()) : s;
}

// The form in which a spoken or typed place reference is compared: "The Room 7405." -> "7405".
// Used both by findPlace and by the loader's ambiguity check, so that whatever the loader accepts
// findPlace resolves to exactly one place.
std::string placeKey(std::string_view text) {
  const std::string lowered = lowerTrimmed(text);
  std::string_view q = lowered;
  for (std::string_view prefix : {"the ", "room ", "rm ", "office "}) q = stripPrefix(q, prefix);
  return std::string(q);
}

// ---- YAML loading -------------------------------------------------------------------------

// Thrown inside the loader only; loadMapFromString turns it into a MapError value.
struct LoadFailure {
  int line;
  std::string reason;
};

int lineOf(const YAML::Node& node) { return node.Mark().line + 1; }

[[noreturn]] void fail(const YAML::Node& node, std::string reason) {
  throw LoadFailure{lineOf(node), std::move(reason)};
}

std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

// Rejects keys not in `allowed` and keys given twice (yaml-cpp keeps both silently).
void checkKeys(const YAML::Node& node, std::string_view what, std::initializer_list<std::string_view> allowed) {
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(kv.first, "unknown key '" + key + "' in " + std::string(what) + " (allowed: " + list + ")");
    }
    if (!seen.insert(key).second) fail(kv.first, "duplicate key '" + key + "' in " + std::string(what));
  }
}

double number(const YAML::Node& node, std::string_view what) {
  if (!node.IsScalar()) fail(node, std::string(what) + " must be a number, got " + describe(node));
  const std::string& s = node.Scalar();
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(value))
    fail(node, std::string(what) + " must be a number, got '" + s + "'");
  return value;
}

std::string text(const YAML::Node& node, std::string_view what) {
  if (!node.IsScalar() || node.Scalar().empty())
    fail(node, std::string(what) + " must be a non-empty text, got " + describe(node));
  // Names go out in replies and as JSON: strict UTF-8 only.
  if (const auto bad = firstInvalidUtf8(node.Scalar()))
    fail(node, std::string(what) + " is " + describeInvalidUtf8(node.Scalar(), *bad));
  return node.Scalar();
}

Vec2 point(const YAML::Node& node, std::string_view what) {
  if (!node.IsSequence() || node.size() != 2)
    fail(node, std::string(what) + " must be a point [x, y], got " + describe(node));
  return {number(node[0], "x coordinate"), number(node[1], "y coordinate")};
}

struct WallAt {
  Segment segment;
  int line;
};

void addWall(std::vector<WallAt>& walls, const Vec2& a, const Vec2& b, const YAML::Node& where) {
  if ((b - a).norm() < 1e-9)
    fail(where, "zero-length wall at (" + std::to_string(a.x()) + ", " + std::to_string(a.y()) + ")");
  walls.push_back({{a, b}, lineOf(where)});
}

// A wall entry is either [x1, y1, x2, y2] or {chain: [[x, y], ...], closed: bool}.
void parseWall(const YAML::Node& node, std::vector<WallAt>& walls) {
  if (node.IsSequence()) {
    if (node.size() != 4)
      fail(node, "a wall segment must be [x1, y1, x2, y2], got " + std::to_string(node.size()) + " values");
    const Vec2 a{number(node[0], "x1"), number(node[1], "y1")};
    const Vec2 b{number(node[2], "x2"), number(node[3], "y2")};
    addWall(walls, a, b, node);
    return;
  }
  if (!node.IsMap()) fail(node, "a wall must be [x1, y1, x2, y2] or {chain: [[x, y], ...]}, got " + describe(node));
  checkKeys(node, "wall", {"chain", "closed"});
  const YAML::Node chain = node["chain"];
  if (!chain) fail(node, "wall has no 'chain'");
  if (!chain.IsSequence() || chain.size() < 2) fail(chain, "a wall chain needs a list of at least two points");
  bool closed = false;
  if (const YAML::Node c = node["closed"]) {
    if (!c.IsScalar() || (c.Scalar() != "true" && c.Scalar() != "false"))
      fail(c, "'closed' must be true or false, got " + describe(c));
    closed = c.Scalar() == "true";
  }
  std::vector<Vec2> points;
  for (const auto& p : chain) points.push_back(point(p, "chain point"));
  for (std::size_t i = 0; i + 1 < points.size(); ++i) addWall(walls, points[i], points[i + 1], chain[i + 1]);
  if (closed) addWall(walls, points.back(), points.front(), chain);
}

struct PlaceAt {
  Place place;
  int line;
  int poseLine;
};

PlaceAt parsePlace(const YAML::Node& node) {
  if (!node.IsMap()) fail(node, "a place must be a mapping with id, name, kind and pose");
  checkKeys(node, "place", {"id", "name", "aliases", "kind", "occupant", "pose"});
  PlaceAt out{{}, lineOf(node), lineOf(node)};
  Place& p = out.place;
  if (!node["id"]) fail(node, "place has no 'id'");
  p.id = text(node["id"], "place id");
  const std::string who = "place '" + p.id + "'";
  if (!node["name"]) fail(node, who + " has no 'name'");
  p.name = text(node["name"], who + " name");
  if (!node["kind"]) fail(node, who + " has no 'kind'");
  const std::string kind = text(node["kind"], who + " kind");
  const auto parsed = parsePlaceKind(kind);
  if (!parsed)
    fail(node["kind"], who + " has unknown kind '" + kind +
                           "' (office, meeting_room, kitchen, elevator, lab, printer_room, "
                           "restroom, lobby, storage, other)");
  p.kind = *parsed;
  if (const YAML::Node aliases = node["aliases"]) {
    if (!aliases.IsSequence()) fail(aliases, who + " aliases must be a list of texts");
    for (const auto& a : aliases) p.aliases.push_back(text(a, who + " alias"));
  }
  if (const YAML::Node occupant = node["occupant"]) p.occupant = text(occupant, who + " occupant");
  const YAML::Node pose = node["pose"];
  if (!pose) fail(node, who + " has no 'pose'");
  if (!pose.IsSequence() || pose.size() != 3)
    fail(pose, who + " pose must be [x, y, theta_degrees], got " + describe(pose));
  p.pose = {number(pose[0], who + " pose x"), number(pose[1], who + " pose y"),
            normalizeAngle(number(pose[2], who + " pose theta") * std::numbers::pi / 180.0)};
  out.poseLine = lineOf(pose);
  return out;
}

Map parseMap(const YAML::Node& root) {
  // An empty file has no line of its own: the first.
  if (!root.IsMap())
    throw LoadFailure{std::max(1, lineOf(root)), "a map file must be a mapping with name, walls and places"};
  checkKeys(root, "map", {"name", "units", "clearance", "walls", "places"});
  if (!root["name"]) fail(root, "map has no 'name'");
  std::string name = text(root["name"], "map name");
  if (const YAML::Node units = root["units"]) {
    const std::string u = text(units, "units");
    if (u != "metres" && u != "meters") fail(units, "units must be 'metres', got '" + u + "'");
  }
  double clearance = 0.35;
  if (const YAML::Node c = root["clearance"]) {
    clearance = number(c, "clearance");
    if (clearance < 0) fail(c, "clearance must not be negative");
  }

  const YAML::Node wallsNode = root["walls"];
  if (!wallsNode) fail(root, "map has no 'walls'");
  if (!wallsNode.IsSequence()) fail(wallsNode, "'walls' must be a list");
  std::vector<WallAt> walls;
  for (const auto& w : wallsNode) parseWall(w, walls);

  const YAML::Node placesNode = root["places"];
  if (!placesNode) fail(root, "map has no 'places'");
  if (!placesNode.IsSequence()) fail(placesNode, "'places' must be a list");
  std::vector<PlaceAt> places;
  // Every way of naming a place (id, name, alias) must resolve to one place only.
  std::map<std::string, std::size_t> owner;
  std::set<std::string> ids;
  for (const auto& node : placesNode) {
    PlaceAt at = parsePlace(node);
    const Place& p = at.place;
    if (!ids.insert(p.id).second) {
      const auto first =
          std::find_if(places.begin(), places.end(), [&](const PlaceAt& q) { return q.place.id == p.id; });
      throw LoadFailure{
          at.line, "duplicate place id '" + p.id + "' (first defined at line " + std::to_string(first->line) + ")"};
    }
    std::vector<std::pair<std::string, std::string>> names{{"id", p.id}, {"name", p.name}};
    for (const auto& a : p.aliases) names.emplace_back("alias", a);
    std::set<std::string> own;
    for (const auto& [what, n] : names) {
      const std::string key = placeKey(n);
      if (key.empty()) throw LoadFailure{at.line, "place '" + p.id + "' has an empty " + what};
      const auto it = owner.find(key);
      if (it != owner.end())
        throw LoadFailure{at.line, "the " + what + " '" + n + "' of place '" + p.id + "' is already used by place '" +
                                       places[it->second].place.id + "' (line " +
                                       std::to_string(places[it->second].line) + ")"};
      own.insert(key);
    }
    for (const auto& key : own) owner.emplace(key, places.size());
    for (const auto& w : walls) {
      const double d = distancePointToSegment(p.pose.position(), w.segment);
      if (d < clearance) {
        std::ostringstream reason;
        reason.precision(3);
        reason << "place '" << p.id << "' pose (" << p.pose.x << ", " << p.pose.y << ") is " << d
               << " m from the wall of line " << w.line << ", inside the clearance of " << clearance << " m";
        throw LoadFailure{at.poseLine, reason.str()};
      }
    }
    places.push_back(std::move(at));
  }

  std::vector<Segment> segments;
  for (auto& w : walls) segments.push_back(w.segment);
  std::vector<Place> result;
  for (auto& p : places) result.push_back(std::move(p.place));
  return Map(std::move(name), std::move(segments), std::move(result));
}

std::optional<std::string> readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string_view toString(PlaceKind kind) {
  switch (kind) {
    case PlaceKind::Office: return "office";
    case PlaceKind::MeetingRoom: return "meeting_room";
    case PlaceKind::Kitchen: return "kitchen";
    case PlaceKind::Elevator: return "elevator";
    case PlaceKind::Lab: return "lab";
    case PlaceKind::PrinterRoom: return "printer_room";
    case PlaceKind::Restroom: return "restroom";
    case PlaceKind::Lobby: return "lobby";
    case PlaceKind::Storage: return "storage";
    case PlaceKind::Other: return "other";
  }
  return "other";
}

std::optional<PlaceKind> parsePlaceKind(std::string_view text) {
  for (PlaceKind k :
       {PlaceKind::Office, PlaceKind::MeetingRoom, PlaceKind::Kitchen, PlaceKind::Elevator, PlaceKind::Lab,
        PlaceKind::PrinterRoom, PlaceKind::Restroom, PlaceKind::Lobby, PlaceKind::Storage, PlaceKind::Other})
    if (text == toString(k)) return k;
  return std::nullopt;
}

Map::Map(std::string name, std::vector<Segment> walls, std::vector<Place> places)
    : name_(std::move(name)), walls_(std::move(walls)), places_(std::move(places)) {
  bool first = true;
  auto extend = [&](const Vec2& p) {
    if (first) {
      bounds_.min = bounds_.max = p;
      first = false;
    }
    bounds_.min = bounds_.min.cwiseMin(p);
    bounds_.max = bounds_.max.cwiseMax(p);
  };
  for (const auto& w : walls_) {
    extend(w.a);
    extend(w.b);
  }
  for (const auto& p : places_) extend(p.pose.position());
}

const Place* Map::findPlace(std::string_view text) const {
  const std::string query = placeKey(text);
  if (query.empty()) return nullptr;
  // In order of precedence: ids, display names, aliases, then the occupant's name.
  for (const auto& p : places_)
    if (placeKey(p.id) == query) return &p;
  for (const auto& p : places_)
    if (placeKey(p.name) == query) return &p;
  for (const auto& p : places_)
    for (const auto& a : p.aliases)
      if (placeKey(a) == query) return &p;
  for (const auto& p : places_)
    if (!p.occupant.empty() && placeKey(p.occupant) == query) return &p;
  return nullptr;
}

std::optional<std::size_t> Map::indexOf(std::string_view id) const {
  for (std::size_t i = 0; i < places_.size(); ++i)
    if (places_[i].id == id) return i;
  return std::nullopt;
}

std::string MapError::message() const {
  return source + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + reason;
}

MapLoadResult loadMapFromString(std::string_view yaml, std::string_view source) {
  try {
    return parseMap(YAML::Load(std::string(yaml)));
  } catch (const LoadFailure& f) {
    return MapError{std::string(source), f.line, f.reason};
  } catch (const YAML::Exception& e) {
    return MapError{std::string(source), e.mark.is_null() ? 0 : e.mark.line + 1, "YAML syntax error: " + e.msg};
  }
}

MapLoadResult loadMap(const std::filesystem::path& path) {
  const auto content = readFile(path);
  if (!content) return MapError{path.string(), 0, "cannot read the map file"};
  return loadMapFromString(*content, path.string());
}

MapLoadResult loadVectorMap(const std::filesystem::path& path) {
  const auto content = readFile(path);
  if (!content) return MapError{path.string(), 0, "cannot read the vector map file"};
  std::vector<Segment> walls;
  std::istringstream in(*content);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    double v[4];
    const char* p = line.data();
    const char* end = line.data() + line.size();
    int got = 0;
    for (; got < 4; ++got) {
      while (p < end && (*p == ' ' || *p == '\t')) ++p;
      if (got > 0) {
        if (p == end || *p != ',') break;
        ++p;
        while (p < end && (*p == ' ' || *p == '\t')) ++p;
      }
      const auto [next, ec] = std::from_chars(p, end, v[got]);
      if (ec != std::errc() || !std::isfinite(v[got])) break;
      p = next;
    }
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    if (got != 4 || p != end)
      return MapError{path.string(), number, "expected four comma-separated numbers x1,y1,x2,y2, got '" + line + "'"};
    const Segment s{{v[0], v[1]}, {v[2], v[3]}};
    if (s.length() < 1e-9) return MapError{path.string(), number, "zero-length wall '" + line + "'"};
    walls.push_back(s);
  }
  if (walls.empty()) return MapError{path.string(), 0, "the vector map has no walls"};
  return Map(path.stem().string(), std::move(walls), {});
}

std::filesystem::path defaultMapPath() { return COBOT_DEFAULT_MAP; }

}  // namespace cobot
