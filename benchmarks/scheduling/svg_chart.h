// Minimal SVG charts for the scheduler benchmarks (no plotting tool on these machines): bars
// per labelled item, and lines over a logarithmic or linear x axis.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace cobot::scheduling::bench {

struct Series {
  std::string name;
  std::vector<double> x, y;
};

struct Chart {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
};

// Bars of `values` over `labels`, with a dashed horizontal line at `target` if given.
void writeBarChart(const std::filesystem::path& file, const Chart& chart, const std::vector<std::string>& labels,
                   const std::vector<double>& values, const double* target = nullptr);

// One polyline with markers per series.
void writeLineChart(const std::filesystem::path& file, const Chart& chart, const std::vector<Series>& series);

}  // namespace cobot::scheduling::bench
