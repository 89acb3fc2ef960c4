#include "benchmarks/dialog/bench_data.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cobot::dialog {
namespace {

std::vector<std::string> splitTabs(const std::string& line, char sep = '\t') {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, sep)) out.push_back(field);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

std::vector<std::vector<std::string>> readRows(const std::string& path, std::size_t columns) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    auto row = splitTabs(line);
    while (row.size() < columns) row.emplace_back();
    if (row.size() != columns)
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected " + std::to_string(columns) + " columns");
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string field(const std::string& s) { return s == "-" ? std::string() : s; }

}  // namespace

Map loadFloor(const std::string& path) {
  std::vector<Place> places;
  for (const auto& row : readRows(path, 5)) {
    Place p;
    p.id = row[0];
    p.name = row[1];
    const auto kind = parsePlaceKind(row[2]);
    if (!kind) throw std::runtime_error(path + ": unknown kind " + row[2]);
    p.kind = *kind;
    p.occupant = row[3];
    if (!row[4].empty()) p.aliases = splitTabs(row[4], ';');
    places.push_back(std::move(p));
  }
  return Map("bench floor", {}, std::move(places));
}

std::vector<Example> loadExamples(const std::string& path) {
  std::vector<Example> out;
  for (const auto& row : readRows(path, 8)) {
    const auto intent = parseIntent(row[1]);
    if (!intent) throw std::runtime_error(path + ": unknown intent " + row[1]);
    out.push_back(
        {row[0], *intent, field(row[2]), field(row[3]), field(row[4]), field(row[5]), field(row[6]), field(row[7])});
  }
  return out;
}

}  // namespace cobot::dialog
