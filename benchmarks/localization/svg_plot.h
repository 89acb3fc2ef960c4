// Minimal SVG line plots for the localization benchmarks' pictures: panels side by side, each
// with polylines (trajectories, errors over time) over optional background segments (walls).
#pragma once

#include "common/geometry.h"

#include <filesystem>
#include <string>
#include <vector>

namespace cobot::localization::bench {

struct Series {
  std::string label;
  std::string color;  // any SVG colour
  std::vector<Vec2> points;
  bool dots = false;  // markers instead of a line
};

struct Panel {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  std::vector<Segment> background;
  bool equal_aspect = false;  // for maps
};

// Throws std::runtime_error if the file cannot be written.
void writeSvg(const std::filesystem::path& path, const std::string& title, const std::vector<Panel>& panels);

}  // namespace cobot::localization::bench
