// The building map: walls as line segments and the named places robots go to.
// Loaded from a documented YAML format (docs in deploy/maps/README.md); a broken file is
// rejected with its line and the reason. The project ships a default office floor.
#pragma once

#include "common/geometry.h"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace cobot {

enum class PlaceKind {
  Office,
  MeetingRoom,
  Kitchen,
  Elevator,
  Lab,
  PrinterRoom,
  Restroom,
  Lobby,
  Storage,
  Other,
};

std::string_view toString(PlaceKind kind);
std::optional<PlaceKind> parsePlaceKind(std::string_view text);

struct Place {
  std::string id;                    // canonical: the room number ("7405") or a unique name
  std::string name;                  // display name ("Meeting room 7405")
  std::vector<std::string> aliases;  // other ways people say it ("the meeting room")
  PlaceKind kind = PlaceKind::Other;
  std::string occupant;  // for offices: who works there ("Manuela Veloso"), may be empty
  Pose2 pose;            // where the robot stops (default map: inside the door, facing in)
};

struct MapBounds {
  Vec2 min{0, 0};
  Vec2 max{0, 0};
};

class Map {
 public:
  Map() = default;
  Map(std::string name, std::vector<Segment> walls, std::vector<Place> places);

  const std::string& name() const { return name_; }
  const std::vector<Segment>& walls() const { return walls_; }
  const std::vector<Place>& places() const { return places_; }
  MapBounds bounds() const { return bounds_; }

  // Finds a place by id, display name, alias or (last) occupant, case-insensitively and ignoring
  // a leading "the " / "room " ("Room 7405", "7405", "the meeting room" all work). Null if none.
  const Place* findPlace(std::string_view text) const;
  // Index of the place with canonical id `id` in places(), if any.
  std::optional<std::size_t> indexOf(std::string_view id) const;

 private:
  std::string name_;
  std::vector<Segment> walls_;
  std::vector<Place> places_;
  MapBounds bounds_;
};

struct MapError {
  std::string source;  // file name or "<string>"
  int line = 0;        // 1-based, 0 when not tied to a line
  std::string reason;
  std::string message() const;  // "office.yaml:12: place '7405' has no pose"
};

using MapLoadResult = std::variant<Map, MapError>;

MapLoadResult loadMap(const std::filesystem::path& path);
MapLoadResult loadMapFromString(std::string_view yaml, std::string_view source = "<string>");
// A plain list of "x1,y1,x2,y2" wall lines (the CoBot/EnML vector map format, e.g. GHC4),
// with no places.
MapLoadResult loadVectorMap(const std::filesystem::path& path);

// The default office floor shipped with the project (deploy/maps/office_floor.yaml).
std::filesystem::path defaultMapPath();

}  // namespace cobot
