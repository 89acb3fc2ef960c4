#include "benchmarks/scheduling/svg_chart.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cobot::scheduling::bench {
namespace {

constexpr double kWidth = 720, kHeight = 420, kLeft = 70, kRight = 20, kTop = 40, kBottom = 90;
const char* const kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

struct Axis {
  double lo, hi;
  bool log;
  double map(double v, double from, double to) const {
    const double a = log ? std::log10(lo) : lo, b = log ? std::log10(hi) : hi;
    const double t = ((log ? std::log10(v) : v) - a) / (b - a);
    return from + t * (to - from);
  }
  std::vector<double> ticks() const {
    std::vector<double> out;
    if (log) {
      for (double d = std::pow(10.0, std::floor(std::log10(lo))); d <= hi * 1.0001; d *= 10) {
        for (double m : {1.0, 2.0, 5.0}) {
          if (d * m >= lo * 0.9999 && d * m <= hi * 1.0001) out.push_back(d * m);
        }
      }
      return out;
    }
    const double step = std::pow(10.0, std::floor(std::log10((hi - lo) / 4)));
    const double nice = (hi - lo) / step > 10 ? step * 2 : step;
    for (double v = std::ceil(lo / nice) * nice; v <= hi + 1e-9; v += nice) out.push_back(v);
    return out;
  }
};

Axis axisOf(std::vector<double> values, bool log, bool from_zero) {
  std::erase_if(values, [&](double v) { return !std::isfinite(v) || (log && v <= 0); });
  if (values.empty()) return {1, 10, log};
  double lo = *std::min_element(values.begin(), values.end()), hi = *std::max_element(values.begin(), values.end());
  if (from_zero && !log) lo = std::min(lo, 0.0);
  if (log) {
    lo = std::pow(10.0, std::floor(std::log10(lo)));
    hi = std::pow(10.0, std::ceil(std::log10(hi)));
  } else if (hi - lo < 1e-12) {
    hi = lo + 1;
  } else {
    hi += 0.05 * (hi - lo);
  }
  return {lo, hi, log};
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void frame(std::ostringstream& svg, const Chart& chart, const Axis* x, const Axis& y) {
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kWidth << "' height='" << kHeight
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
  svg << "<text x='" << kWidth / 2 << "' y='22' text-anchor='middle' font-size='15'>" << chart.title << "</text>\n";
  const double bottom = kHeight - kBottom;
  for (double t : y.ticks()) {
    const double py = y.map(t, bottom, kTop);
    svg << "<line x1='" << kLeft << "' x2='" << kWidth - kRight << "' y1='" << py << "' y2='" << py
        << "' stroke='#ddd'/>"
        << "<text x='" << kLeft - 6 << "' y='" << py + 4 << "' text-anchor='end'>" << number(t) << "</text>\n";
  }
  if (x) {
    for (double t : x->ticks()) {
      const double px = x->map(t, kLeft, kWidth - kRight);
      svg << "<line x1='" << px << "' x2='" << px << "' y1='" << kTop << "' y2='" << bottom << "' stroke='#eee'/>"
          << "<text x='" << px << "' y='" << bottom + 16 << "' text-anchor='middle'>" << number(t) << "</text>\n";
    }
  }
  svg << "<rect x='" << kLeft << "' y='" << kTop << "' width='" << kWidth - kLeft - kRight << "' height='"
      << bottom - kTop << "' fill='none' stroke='black'/>\n";
  svg << "<text x='" << kWidth / 2 << "' y='" << kHeight - 12 << "' text-anchor='middle'>" << chart.x_label
      << "</text>\n";
  svg << "<text transform='translate(16," << (kTop + bottom) / 2 << ") rotate(-90)' text-anchor='middle'>"
      << chart.y_label << "</text>\n";
}

void save(const std::filesystem::path& file, std::ostringstream& svg) {
  svg << "</svg>\n";
  std::ofstream out(file);
  if (!(out << svg.str())) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

void writeBarChart(const std::filesystem::path& file, const Chart& chart, const std::vector<std::string>& labels,
                   const std::vector<double>& values, const double* target) {
  std::vector<double> range = values;
  if (target) range.push_back(*target);
  const Axis y = axisOf(range, chart.log_y, true);
  std::ostringstream svg;
  frame(svg, chart, nullptr, y);
  const double bottom = kHeight - kBottom,
               slot = (kWidth - kLeft - kRight) / static_cast<double>(std::max<std::size_t>(1, values.size()));
  const double zero = y.map(std::max(y.lo, 0.0), bottom, kTop);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double px = kLeft + slot * static_cast<double>(i);
    if (std::isfinite(values[i])) {
      const double py = y.map(values[i], bottom, kTop);
      svg << "<rect x='" << px + slot * 0.15 << "' y='" << std::min(py, zero) << "' width='" << slot * 0.7
          << "' height='" << std::abs(zero - py) << "' fill='" << kColors[0] << "'/>"
          << "<text x='" << px + slot / 2 << "' y='" << std::min(py, zero) - 3
          << "' text-anchor='middle' font-size='10'>" << number(std::round(values[i] * 100) / 100) << "</text>\n";
    }
    svg << "<text transform='translate(" << px + slot / 2 << "," << bottom + 12 << ") rotate(45)' font-size='11'>"
        << labels[i] << "</text>\n";
  }
  if (target) {
    const double py = y.map(*target, bottom, kTop);
    svg << "<line x1='" << kLeft << "' x2='" << kWidth - kRight << "' y1='" << py << "' y2='" << py << "' stroke='"
        << kColors[1] << "' stroke-dasharray='6,4'/><text x='" << kWidth - kRight - 4 << "' y='" << py - 4
        << "' text-anchor='end' fill='" << kColors[1] << "'>target " << number(*target) << "</text>\n";
  }
  save(file, svg);
}

void writeLineChart(const std::filesystem::path& file, const Chart& chart, const std::vector<Series>& series) {
  std::vector<double> xs, ys;
  for (const Series& s : series) {
    xs.insert(xs.end(), s.x.begin(), s.x.end());
    ys.insert(ys.end(), s.y.begin(), s.y.end());
  }
  const Axis x = axisOf(xs, chart.log_x, false), y = axisOf(ys, chart.log_y, true);
  std::ostringstream svg;
  frame(svg, chart, &x, y);
  const double bottom = kHeight - kBottom;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const char* color = kColors[k % std::size(kColors)];
    svg << "<polyline fill='none' stroke='" << color << "' stroke-width='2' points='";
    for (std::size_t i = 0; i < s.x.size(); ++i)
      svg << x.map(s.x[i], kLeft, kWidth - kRight) << "," << y.map(s.y[i], bottom, kTop) << " ";
    svg << "'/>\n";
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      svg << "<circle cx='" << x.map(s.x[i], kLeft, kWidth - kRight) << "' cy='" << y.map(s.y[i], bottom, kTop)
          << "' r='3' fill='" << color << "'/>\n";
    }
    svg << "<text x='" << kLeft + 10 << "' y='" << kTop + 16 + 16 * static_cast<double>(k) << "' fill='" << color
        << "'>" << s.name << "</text>\n";
  }
  save(file, svg);
}

}  // namespace cobot::scheduling::bench
