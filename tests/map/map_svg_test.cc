#include "common/map_svg.h"

#include "tests/testing/text.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace cobot {
namespace {

Map smallMap() {
  Place p;
  p.id = "R&D <1>";
  p.name = "Lab";
  p.pose = {1, 1, 0};
  return Map("small", {{{0, 0}, {4, 0}}, {{4, 0}, {4, 2}}, {{0, 0}, {0, 2}}}, {p});
}

// The frame the website draws robots in is the one the picture uses: a circle at map point
// (3, 1.5) is drawn at the frame's pixel of that point, with and without a title.
TEST(MapSvg, TheFrameIsWherePointsAreDrawn) {
  for (const std::string title : {"", "with a title"}) {
    SvgLayers layers;
    layers.title = title;
    layers.pixelsPerMetre = 10;
    layers.margin = 1;
    layers.circles.push_back({{3, 1.5}, 0.25, "blue", true, std::nullopt, ""});
    const SvgFrame f = svgFrame(smallMap(), layers);
    const std::string svg = renderSvg(smallMap(), layers);
    std::ostringstream circle;
    circle.precision(2);
    circle << std::fixed << "cx=\"" << (3 - f.origin_x) * f.scale << "\" cy=\"" << (f.top - 1.5) * f.scale << "\"";
    EXPECT_NE(svg.find(circle.str()), std::string::npos) << circle.str() << "\n" << svg;
    std::ostringstream size;
    size.precision(2);
    size << std::fixed << "width=\"" << f.width << "\" height=\"" << f.height << "\"";
    EXPECT_NE(svg.find(size.str()), std::string::npos) << size.str() << "\n" << svg.substr(0, 200);
  }
}

TEST(MapSvg, DrawsWallsPlacesAndLayers) {
  SvgLayers layers;
  layers.title = "run 1";
  layers.pixelsPerMetre = 10;
  layers.margin = 1;
  layers.polylines.push_back({{{1, 1}, {3, 1}, {3, 1.5}}, "#ff0000", 0.1, true, "plan"});
  layers.circles.push_back({{3, 1.5}, 0.25, "blue", true, 0.0, "cobot1"});
  layers.texts.push_back({{0, 2}, "t = 5 s"});
  const std::string svg = renderSvg(smallMap(), layers);
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // 3 walls and the robot's heading line.
  EXPECT_EQ(testing::occurrences(svg, "<line "), 4u);
  EXPECT_EQ(testing::occurrences(svg, "<polyline "), 1u);
  EXPECT_EQ(testing::occurrences(svg, "<circle "), 1u);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(svg.find(">cobot1<"), std::string::npos);
  EXPECT_NE(svg.find(">plan<"), std::string::npos);
  EXPECT_NE(svg.find(">t = 5 s<"), std::string::npos);
  EXPECT_NE(svg.find(">run 1<"), std::string::npos);
  // Labels are escaped.
  EXPECT_NE(svg.find("R&amp;D &lt;1&gt;"), std::string::npos);
  EXPECT_EQ(svg.find("R&D"), std::string::npos);
  // 4 m + 2 m margin at 10 px/m; 2 m + 2 m margin + 1.5 m title.
  EXPECT_NE(svg.find("width=\"60.00\" height=\"55.00\""), std::string::npos);
  // y points up: the wall at y=0 is drawn lower (greater SVG y) than the one ending at y=2.
  EXPECT_NE(svg.find("<line x1=\"10.00\" y1=\"45.00\" x2=\"50.00\" y2=\"45.00\"/>"), std::string::npos);
  EXPECT_NE(svg.find("x2=\"50.00\" y2=\"25.00\""), std::string::npos);
}

TEST(MapSvg, LabelsCanBeTurnedOff) {
  SvgLayers layers;
  layers.placeLabels = false;
  layers.placeMarkers = false;
  const std::string svg = renderSvg(smallMap(), layers);
  EXPECT_EQ(svg.find("R&amp;D"), std::string::npos);
  EXPECT_EQ(testing::occurrences(svg, "<polygon "), 0u);
}

TEST(MapSvg, WriteSvgWritesTheFileAndThrowsWhenItCannot) {
  const auto path = std::filesystem::path(COBOT_BINARY_DIR) / "tests" / "map_svg_test_small.svg";
  writeSvg(path, smallMap());
  std::ifstream in(path);
  std::stringstream content;
  content << in.rdbuf();
  EXPECT_EQ(content.str(), renderSvg(smallMap()));
  EXPECT_THROW(writeSvg("/nonexistent/dir/x.svg", smallMap()), std::runtime_error);
}

}  // namespace
}  // namespace cobot
