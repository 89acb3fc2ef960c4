// The public vehicle-routing benchmarks as scheduler problems, for the quality benchmark:
// Solomon VRPTW and Li & Lim PDPTW files from ../shared/data/ (read in place, never copied),
// their best-known values, and the real-valued Euclidean length of a schedule. Times are the
// files' units scaled by kScale and rounded up (so a schedule feasible here is feasible with
// real arithmetic too); the objective is vehicles first, then distance in the files' units.
#pragma once

#include "server/scheduling/problem.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cobot::scheduling::bench {

inline constexpr double kScale = 100000.0;  // time units per unit of the instance files

struct Instance {
  std::string name;    // "c101", "lr201", ...
  std::string family;  // "Solomon" or "Li & Lim"
  Problem problem;
  std::vector<std::pair<double, double>> points;  // coordinates of each location
  // Best-known (vehicles first, then distance), from the data folder's tables.
  int bks_vehicles = 0;
  double bks_distance = 0.0;
  // Li & Lim: the best-known solution's routes (task ids), to cross-check the model.
  std::vector<std::vector<TaskId>> bks_routes;
};

// The data folder: $COBOT_DATA_DIR, else ../shared/data next to the source tree.
std::filesystem::path dataDir();

// nullopt when the files are absent; throws std::runtime_error on a malformed file.
std::optional<Instance> loadSolomon(const std::filesystem::path& dir, const std::string& name);
std::optional<Instance> loadLiLim(const std::filesystem::path& dir, const std::string& name);

// The objective of the benchmarks: a vehicle outweighs any total distance.
Objective vehiclesThenDistance();

// Robots used and total Euclidean length (depot to depot) of a schedule.
struct RouteTotals {
  int vehicles = 0;
  double distance = 0.0;
};
RouteTotals totals(const Instance& instance, const Schedule& schedule);

// The given routes of task ids planned as early as possible on robots 0, 1, ... (nullopt if
// a route cannot be timed): used to check the best-known solutions against our model.
std::optional<Schedule> timeRoutes(const Instance& instance, const std::vector<std::vector<TaskId>>& routes);

}  // namespace cobot::scheduling::bench
