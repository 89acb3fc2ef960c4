#include "common/map.h"

#include <algorithm>
#include <cctype>

namespace cobot {
namespace {

std::string lowerTrimmed(std::string_view text) {
  std::string out;
  for (char c : text) out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  const auto b = out.find_first_not_of(" \t");
  const auto e = out.find_last_not_of(" \t.?!");
  return b == std::string::npos ? std::string() : out.substr(b, e - b + 1);
}

std::string_view stripPrefix(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix ? s.substr(prefix.size()) : s;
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
  for (PlaceKind k : {PlaceKind::Office, PlaceKind::MeetingRoom, PlaceKind::Kitchen,
                      PlaceKind::Elevator, PlaceKind::Lab, PlaceKind::PrinterRoom,
                      PlaceKind::Restroom, PlaceKind::Lobby, PlaceKind::Storage, PlaceKind::Other})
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
  const std::string query = lowerTrimmed(text);
  if (query.empty()) return nullptr;
  std::string_view q = query;
  for (std::string_view prefix : {"the ", "room ", "rm ", "office "}) q = stripPrefix(q, prefix);
  for (const auto& p : places_) {
    if (lowerTrimmed(p.id) == q || lowerTrimmed(p.id) == query || lowerTrimmed(p.name) == query ||
        lowerTrimmed(p.name) == q)
      return &p;
  }
  for (const auto& p : places_)
    for (const auto& a : p.aliases) {
      const std::string alias = lowerTrimmed(a);
      std::string_view av = alias;
      if (alias == query || stripPrefix(av, "the ") == q) return &p;
    }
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

}  // namespace cobot
