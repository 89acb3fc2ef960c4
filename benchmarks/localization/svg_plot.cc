#include "benchmarks/localization/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace cobot::localization::bench {
namespace {

constexpr double kWidth = 560, kHeight = 460, kMargin = 56, kTop = 50;

struct Frame {
  Vec2 lo, hi;
  double sx, sy, ox, oy;
  Vec2 map(const Vec2& p) const { return {ox + (p.x() - lo.x()) * sx, oy - (p.y() - lo.y()) * sy}; }
};

Frame frameOf(const Panel& panel, double x0) {
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  auto grow = [&](const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& s : panel.series)
    for (const auto& p : s.points) grow(p);
  for (const auto& s : panel.background) {
    grow(s.a);
    grow(s.b);
  }
  if (lo.x() > hi.x()) lo = hi = Vec2(0, 0);
  if (hi.x() - lo.x() < 1e-9) hi.x() += 1.0;
  if (hi.y() - lo.y() < 1e-9) hi.y() += 1.0;
  const double w = kWidth - 2 * kMargin, h = kHeight - kTop - kMargin;
  Frame f{lo, hi, w / (hi.x() - lo.x()), h / (hi.y() - lo.y()), x0 + kMargin, kHeight - kMargin};
  if (panel.equal_aspect) f.sx = f.sy = std::min(f.sx, f.sy);
  return f;
}

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(4) << v;
  return s.str();
}

std::string text(const std::string& raw) {
  std::string out;
  for (char c : raw) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

}  // namespace

void writeSvg(const std::filesystem::path& path, const std::string& title, const std::vector<Panel>& panels) {
  std::ostringstream svg;
  const double total = kWidth * static_cast<double>(panels.size());
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << total << "' height='" << kHeight
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='" << total / 2 << "' y='18' text-anchor='middle' font-size='15'>" << text(title) << "</text>\n";
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Panel& panel = panels[k];
    const double x0 = kWidth * static_cast<double>(k);
    const Frame f = frameOf(panel, x0);
    const Vec2 a = f.map(f.lo), b = f.map(f.hi);
    svg << "<text x='" << x0 + kWidth / 2 << "' y='38' text-anchor='middle'>" << text(panel.title) << "</text>\n"
        << "<rect x='" << a.x() << "' y='" << b.y() << "' width='" << b.x() - a.x() << "' height='" << a.y() - b.y()
        << "' fill='none' stroke='#888'/>\n"
        << "<text x='" << a.x() << "' y='" << a.y() + 16 << "'>" << num(f.lo.x()) << "</text>"
        << "<text x='" << b.x() << "' y='" << a.y() + 16 << "' text-anchor='end'>" << num(f.hi.x()) << "</text>"
        << "<text x='" << (a.x() + b.x()) / 2 << "' y='" << a.y() + 32 << "' text-anchor='middle'>"
        << text(panel.x_label) << "</text>\n<text x='" << a.x() - 4 << "' y='" << a.y() << "' text-anchor='end'>"
        << num(f.lo.y()) << "</text><text x='" << a.x() - 4 << "' y='" << b.y() + 10 << "' text-anchor='end'>"
        << num(f.hi.y()) << "</text><text transform='translate(" << x0 + 14 << "," << (a.y() + b.y()) / 2
        << ") rotate(-90)' text-anchor='middle'>" << text(panel.y_label) << "</text>\n";
    for (const auto& s : panel.background) {
      const Vec2 p = f.map(s.a), q = f.map(s.b);
      svg << "<line x1='" << p.x() << "' y1='" << p.y() << "' x2='" << q.x() << "' y2='" << q.y()
          << "' stroke='#444' stroke-width='0.8'/>\n";
    }
    double legend_y = b.y() + 14;
    for (const auto& s : panel.series) {
      if (s.dots) {
        for (const auto& p : s.points) {
          const Vec2 q = f.map(p);
          svg << "<circle cx='" << q.x() << "' cy='" << q.y() << "' r='1.5' fill='" << s.color << "'/>";
        }
      } else {
        svg << "<polyline fill='none' stroke-width='1.2' stroke='" << s.color << "' points='";
        for (const auto& p : s.points) {
          const Vec2 q = f.map(p);
          svg << num(q.x()) << ',' << num(q.y()) << ' ';
        }
        svg << "'/>";
      }
      svg << "\n<text x='" << b.x() - 6 << "' y='" << legend_y << "' text-anchor='end' fill='" << s.color << "'>"
          << text(s.label) << "</text>\n";
      legend_y += 15;
    }
  }
  svg << "</svg>\n";
  std::ofstream file(path);
  file << svg.str();
  if (!file) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace cobot::localization::bench
