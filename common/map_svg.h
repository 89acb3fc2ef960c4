// Pictures of the building map as SVG: walls, places with their labels, and layers on top of
// them (planned paths and driven trajectories as polylines, robots and people as circles with a
// label and an optional heading). Used to draw plans, simulator runs and benchmark results.
#pragma once

#include "common/geometry.h"
#include "common/map.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cobot {

struct SvgPolyline {
  std::vector<Vec2> points;  // map coordinates, metres
  std::string colour = "#d62728";
  double width = 0.08;  // metres
  bool dashed = false;
  std::string label;  // drawn at the last point when not empty
};

struct SvgCircle {
  Vec2 centre{0, 0};
  double radius = 0.25;  // metres
  std::string colour = "#1f77b4";
  bool filled = true;
  std::optional<double> heading;  // radians; drawn as a line from the centre to the rim
  std::string label;              // drawn beside the circle when not empty
};

struct SvgText {
  Vec2 at{0, 0};
  std::string text;
  std::string colour = "#000000";
  double size = 0.5;  // metres
};

struct SvgLayers {
  std::string title;  // drawn above the map when not empty
  double pixelsPerMetre = 20.0;
  double margin = 1.0;       // metres of white around the map
  bool placeMarkers = true;  // a small arrow at each place's pose
  bool placeLabels = true;   // each place's id beside its marker
  std::vector<SvgPolyline> polylines;
  std::vector<SvgCircle> circles;
  std::vector<SvgText> texts;
};

// Where renderSvg() draws map coordinates: pixel x = (x - origin_x) * scale, pixel y =
// (top - y) * scale, in a picture width x height pixels (the website draws robots over it).
struct SvgFrame {
  double origin_x = 0.0;
  double top = 0.0;
  double scale = 1.0;
  double width = 0.0;
  double height = 0.0;
};
SvgFrame svgFrame(const Map& map, const SvgLayers& layers = {});

// A complete SVG document; y of the map points up (the picture is flipped, as on a plan).
std::string renderSvg(const Map& map, const SvgLayers& layers = {});
// Writes renderSvg() to `path`; throws std::runtime_error when the file cannot be written.
void writeSvg(const std::filesystem::path& path, const Map& map, const SvgLayers& layers = {});

}  // namespace cobot
