#include "common/map_svg.h"

#include "common/svg.h"

#include <cmath>
#include <sstream>

namespace cobot {
namespace {

// Map metres to SVG user units (pixels), flipping y so that north is up.
struct Frame {
  Vec2 min;
  double top;  // map y at the top edge of the picture
  double scale;
  double x(double mx) const { return (mx - min.x()) * scale; }
  double y(double my) const { return (top - my) * scale; }
};

}  // namespace

SvgFrame svgFrame(const Map& map, const SvgLayers& layers) {
  const MapBounds b = map.bounds();
  const double titleSpace = layers.title.empty() ? 0.0 : 1.5;
  const double s = layers.pixelsPerMetre;
  return {b.min.x() - layers.margin, b.max.y() + layers.margin + titleSpace, s,
          (b.max.x() - b.min.x() + 2 * layers.margin) * s,
          (b.max.y() - b.min.y() + 2 * layers.margin + titleSpace) * s};
}

std::string renderSvg(const Map& map, const SvgLayers& layers) {
  const MapBounds b = map.bounds();
  const SvgFrame frame = svgFrame(map, layers);
  const Frame f{Vec2(frame.origin_x, b.min.y() - layers.margin), frame.top, frame.scale};
  const double width = frame.width;
  const double height = frame.height;
  const double s = f.scale;

  std::ostringstream o;
  o.precision(2);
  o << std::fixed;
  o << svgStart(width, height);
  if (!layers.title.empty())
    o << "<text x=\"" << 0.5 * s << "\" y=\"" << 1.1 * s << "\" font-size=\"" << 0.8 * s << "\">"
      << svgEscape(layers.title) << "</text>\n";

  o << "<g stroke=\"#222\" stroke-width=\"" << 0.1 * s << "\" stroke-linecap=\"round\">\n";
  for (const auto& w : map.walls())
    o << "<line x1=\"" << f.x(w.a.x()) << "\" y1=\"" << f.y(w.a.y()) << "\" x2=\"" << f.x(w.b.x()) << "\" y2=\""
      << f.y(w.b.y()) << "\"/>\n";
  o << "</g>\n";

  if (layers.placeMarkers || layers.placeLabels) {
    o << "<g font-size=\"" << 0.4 * s << "\" fill=\"#555\">\n";
    for (const auto& p : map.places()) {
      const double px = f.x(p.pose.x), py = f.y(p.pose.y);
      if (layers.placeMarkers) {
        const double c = std::cos(p.pose.theta), sn = std::sin(p.pose.theta);
        // A small triangle pointing along the pose's heading.
        const Vec2 tip(px + 0.35 * s * c, py - 0.35 * s * sn);
        const Vec2 l(px - 0.2 * s * c - 0.18 * s * sn, py + 0.2 * s * sn - 0.18 * s * c);
        const Vec2 r(px - 0.2 * s * c + 0.18 * s * sn, py + 0.2 * s * sn + 0.18 * s * c);
        o << "<polygon fill=\"#2ca02c\" points=\"" << tip.x() << ',' << tip.y() << ' ' << l.x() << ',' << l.y() << ' '
          << r.x() << ',' << r.y() << "\"/>\n";
      }
      if (layers.placeLabels)
        o << "<text x=\"" << px + 0.3 * s << "\" y=\"" << py + 0.15 * s << "\">" << svgEscape(p.id) << "</text>\n";
    }
    o << "</g>\n";
  }

  for (const auto& line : layers.polylines) {
    if (line.points.empty()) continue;
    o << "<polyline fill=\"none\" stroke=\"" << svgEscape(line.colour) << "\" stroke-width=\"" << line.width * s
      << "\" stroke-linejoin=\"round\""
      << (line.dashed ? " stroke-dasharray=\"" + std::to_string(4 * line.width * s) + "\"" : "") << " points=\"";
    for (const auto& p : line.points) o << f.x(p.x()) << ',' << f.y(p.y()) << ' ';
    o << "\"/>\n";
    if (!line.label.empty())
      o << "<text x=\"" << f.x(line.points.back().x()) + 0.3 * s << "\" y=\"" << f.y(line.points.back().y()) - 0.3 * s
        << "\" font-size=\"" << 0.45 * s << "\" fill=\"" << svgEscape(line.colour) << "\">" << svgEscape(line.label)
        << "</text>\n";
  }

  for (const auto& c : layers.circles) {
    const double cx = f.x(c.centre.x()), cy = f.y(c.centre.y()), r = c.radius * s;
    o << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"" << r << "\" stroke=\"" << svgEscape(c.colour)
      << "\" stroke-width=\"" << 0.05 * s << "\" fill=\"" << (c.filled ? svgEscape(c.colour) : std::string("none"))
      << "\" fill-opacity=\"0.6\"/>\n";
    if (c.heading)
      o << "<line x1=\"" << cx << "\" y1=\"" << cy << "\" x2=\"" << cx + r * std::cos(*c.heading) << "\" y2=\""
        << cy - r * std::sin(*c.heading) << "\" stroke=\"black\" stroke-width=\"" << 0.05 * s << "\"/>\n";
    if (!c.label.empty())
      o << "<text x=\"" << cx + r + 0.1 * s << "\" y=\"" << cy - r << "\" font-size=\"" << 0.45 * s << "\" fill=\""
        << svgEscape(c.colour) << "\">" << svgEscape(c.label) << "</text>\n";
  }

  for (const auto& t : layers.texts)
    o << "<text x=\"" << f.x(t.at.x()) << "\" y=\"" << f.y(t.at.y()) << "\" font-size=\"" << t.size * s << "\" fill=\""
      << svgEscape(t.colour) << "\">" << svgEscape(t.text) << "</text>\n";

  o << "</svg>\n";
  return o.str();
}

void writeSvg(const std::filesystem::path& path, const Map& map, const SvgLayers& layers) {
  writeSvgFile(path, renderSvg(map, layers));
}

}  // namespace cobot
