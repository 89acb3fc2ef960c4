// Global planner against the true shortest collision-free path (the travel oracle's visibility
// graph) over all pairs of places of the default map and over seeded free points of the real
// CoBot floor GHC4 (when /work/shared/data is present): success, length ratio, time, clearance.
// Prints a markdown section for benchmarks/RESULTS.md and writes SVGs of a few plans.
//
//   navigation_benchmark [--points N] [--svg DIR] [--seed S]
#include "common/map.h"
#include "common/map_svg.h"
#include "common/travel_oracle.h"
#include "robot/navigation/planner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace cobot;
using Clock = std::chrono::steady_clock;

const std::filesystem::path kGhc4 = "/work/shared/data/maps/ghc4/GHC4_vector.txt";

struct Query {
  Vec2 a, b;
  std::optional<double> optimum;
  std::optional<navigation::Plan> plan;
  std::string failure;
  double ms = 0.0;
  double clearance = 0.0;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

double minClearance(const std::vector<Vec2>& path, const std::vector<Segment>& walls) {
  double best = 1e9;
  for (std::size_t i = 1; i < path.size(); ++i)
    for (const Segment& w : walls) best = std::min(best, distanceSegmentToSegment({path[i - 1], path[i]}, w));
  return best;
}

void report(const std::string& name, const Map& map, std::vector<Query>& queries, double build_ms,
            std::size_t milestones, const std::filesystem::path& svg_dir, const TravelOracle& oracle) {
  std::size_t reachable = 0, solved = 0, within_1s = 0, false_paths = 0;
  std::vector<double> ratios, times, clearances;
  for (const Query& q : queries) {
    times.push_back(q.ms);
    if (!q.optimum) {
      false_paths += q.plan.has_value();
      continue;
    }
    ++reachable;
    if (!q.plan) continue;
    ++solved;
    within_1s += q.ms <= 1000.0;
    ratios.push_back(q.plan->length / std::max(*q.optimum, 1e-9));
    clearances.push_back(q.clearance);
  }
  const double min_clearance = clearances.empty() ? 0.0 : *std::min_element(clearances.begin(), clearances.end());
  std::printf("\n### %s\n\n", name.c_str());
  std::printf("%zu walls; roadmap %zu milestones built in %.0f ms (once per map).\n\n", map.walls().size(), milestones,
              build_ms);
  std::printf("| measure | value | goal |\n|---|---|---|\n");
  std::printf("| queries (optimum exists) | %zu (%zu) | |\n", queries.size(), reachable);
  std::printf("| success within 1 s | %.2f%% (%zu/%zu) | >= 99%% |\n",
              reachable ? 100.0 * within_1s / reachable : 100.0, within_1s, reachable);
  std::printf("| plans where the oracle has none | %zu | 0 |\n", false_paths);
  std::printf("| plan time median / p99 / max | %.2f / %.2f / %.2f ms | median <= 50 ms |\n", percentile(times, 0.5),
              percentile(times, 0.99), percentile(times, 1.0));
  std::printf("| length / optimum median / p99 / worst | %.4f / %.4f / %.4f | <= 1.02 / - / <= 1.05 |\n",
              percentile(ratios, 0.5), percentile(ratios, 0.99), percentile(ratios, 1.0));
  std::printf("| minimum clearance | %.3f m | >= 0.350 m |\n", min_clearance);

  if (svg_dir.empty()) return;
  // The three worst ratios and two typical ones, each beside the oracle's path.
  std::vector<const Query*> solved_q;
  for (const Query& q : queries)
    if (q.plan && q.optimum) solved_q.push_back(&q);
  std::sort(solved_q.begin(), solved_q.end(), [](const Query* x, const Query* y) {
    return x->plan->length / *x->optimum > y->plan->length / *y->optimum;
  });
  SvgLayers layers;
  layers.title = name + ": planner (red) beside the visibility-graph optimum (blue, dashed)";
  layers.placeLabels = false;
  std::vector<const Query*> shown(solved_q.begin(), solved_q.begin() + std::min<std::ptrdiff_t>(3, solved_q.size()));
  if (solved_q.size() > 5) {
    shown.push_back(solved_q[solved_q.size() / 2]);
    shown.push_back(solved_q[solved_q.size() / 3]);
  }
  for (const Query* q : shown) {
    char label[64];
    std::snprintf(label, sizeof label, "x%.3f", q->plan->length / *q->optimum);
    if (auto opt = oracle.path(q->a, q->b)) layers.polylines.push_back({*opt, "#1f77b4", 0.08, true, ""});
    layers.polylines.push_back({q->plan->points, "#d62728", 0.06, false, label});
  }
  std::filesystem::create_directories(svg_dir);
  const auto file = svg_dir / ("navigation_" + map.name() + ".svg");
  writeSvg(file, map, layers);
  std::printf("\nPicture: `%s`.\n", file.string().c_str());
}

void run(const std::string& name, const Map& map, const std::vector<std::pair<Vec2, Vec2>>& pairs,
         const std::filesystem::path& svg_dir, const TravelOracle& oracle,
         const std::vector<std::optional<double>>& optima) {
  const auto t0 = Clock::now();
  navigation::GlobalPlanner planner(map);
  const double build_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  std::vector<Query> queries;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    Query q{pairs[i].first, pairs[i].second, optima[i], std::nullopt, "", 0.0, 0.0};
    const auto s = Clock::now();
    auto result = planner.plan({q.a.x(), q.a.y(), 0}, {q.b.x(), q.b.y(), 0});
    q.ms = std::chrono::duration<double, std::milli>(Clock::now() - s).count();
    if (auto* p = std::get_if<navigation::Plan>(&result)) {
      q.plan = *p;
      q.clearance = minClearance(p->points, map.walls());
    } else {
      q.failure = std::get<navigation::PlanFailure>(result).reason;
    }
    queries.push_back(std::move(q));
  }
  report(name, map, queries, build_ms, planner.roadmapMilestones(), svg_dir, oracle);
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t points = 40;
  std::uint32_t seed = 1;
  std::filesystem::path svg_dir;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--points")
      points = std::stoul(argv[i + 1]);
    else if (flag == "--svg")
      svg_dir = argv[i + 1];
    else if (flag == "--seed")
      seed = static_cast<std::uint32_t>(std::stoul(argv[i + 1]));
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  navigation::seedPlanners(seed);
  std::printf(
      "## Navigation\n\nGlobal planner (OMPL PRM* roadmap + A* + smoothing, clearance 0.35 m) against the\n"
      "visibility-graph optimum of common/travel_oracle. Command: `navigation_benchmark --points %zu --seed %u`.\n",
      points, seed);

  auto loaded = loadMap(defaultMapPath());
  if (auto* map = std::get_if<Map>(&loaded)) {
    const TravelOracle oracle(*map);
    std::vector<std::pair<Vec2, Vec2>> pairs;
    std::vector<std::optional<double>> optima;
    const auto& places = map->places();
    for (std::size_t i = 0; i < places.size(); ++i)
      for (std::size_t j = i + 1; j < places.size(); ++j) {
        pairs.emplace_back(places[i].pose.position(), places[j].pose.position());
        optima.push_back(oracle.placeDistance(i, j));
      }
    run("Default map (" + map->name() + "), all pairs of places", *map, pairs, svg_dir, oracle, optima);
  } else {
    std::printf("\nDefault map not loaded: %s\n", std::get<MapError>(loaded).message().c_str());
  }

  if (!std::filesystem::exists(kGhc4)) {
    std::printf("\nGHC4 map absent (%s): skipped.\n", kGhc4.c_str());
    return 0;
  }
  auto ghc4 = loadVectorMap(kGhc4);
  if (auto* map = std::get_if<Map>(&ghc4)) {
    const TravelOracle oracle(*map);
    // Free points inside the building: uniform in the bounds, kept when they keep the clearance
    // and the oracle joins them to the first kept point (so not outside the outer walls).
    std::mt19937 rng(seed);
    const MapBounds b = map->bounds();
    std::uniform_real_distribution<double> ux(b.min.x(), b.max.x()), uy(b.min.y(), b.max.y());
    std::vector<Vec2> free;
    for (int tries = 0; free.size() < points && tries < 200000; ++tries) {
      const Vec2 p(ux(rng), uy(rng));
      if (!oracle.isFree(p)) continue;
      if (!free.empty() && !oracle.distance(free.front(), p)) continue;
      free.push_back(p);
    }
    std::vector<std::pair<Vec2, Vec2>> pairs;
    std::vector<std::optional<double>> optima;
    for (std::size_t i = 0; i < free.size(); ++i)
      for (std::size_t j = i + 1; j < free.size(); ++j) {
        pairs.emplace_back(free[i], free[j]);
        optima.push_back(oracle.distance(free[i], free[j]));
      }
    run("GHC4 (real CoBot floor), all pairs of " + std::to_string(free.size()) + " seeded free points", *map, pairs,
        svg_dir, oracle, optima);
  } else {
    std::printf("\nGHC4 not loaded: %s\n", std::get<MapError>(ghc4).message().c_str());
  }
  return 0;
}
