// Localization in simulation: position/heading RMSE against ground truth with range noise,
// odometry noise and passers-by, time per scan, divergence over seeded runs, and recovery from
// a 1 m / 30 degree kidnap. Writes a picture per map (estimated vs true trajectory, error over
// time) and how fast it finds itself with no initial pose. Usage: localization_sim_bench
// [--runs N] [--kidnap-runs N] [--global-runs N] [--seconds S] [--maps default,synthetic,ghc4]
// [--out DIR]
#include "benchmarks/localization/sim_run.h"
#include "benchmarks/localization/svg_plot.h"
#include "tests/localization/testkit/sim_laser.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <vector>

using namespace cobot;
using namespace cobot::localization;
using namespace cobot::localization::bench;

namespace {

constexpr double kRad2Deg = 180.0 / std::numbers::pi;
constexpr double kDivergence = 0.5;  // metres: an estimate this far off has diverged

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

void picture(const Map& map, const RunResult& run, const std::filesystem::path& path, const std::string& title) {
  Series truth{"true", "#1f77b4", {}}, est{"estimated", "#d62728", {}};
  Series pos{"position error (cm)", "#d62728", {}}, head{"heading error (deg)", "#2ca02c", {}};
  for (const auto& s : run.samples) {
    truth.points.emplace_back(s.truth.x, s.truth.y);
    est.points.emplace_back(s.estimate.x, s.estimate.y);
    const double t = static_cast<double>(s.t) / 1000.0;
    pos.points.emplace_back(t, 100.0 * std::hypot(s.truth.x - s.estimate.x, s.truth.y - s.estimate.y));
    head.points.emplace_back(t, kRad2Deg * std::abs(normalizeAngle(s.truth.theta - s.estimate.theta)));
  }
  est.dots = true;
  // Only the walls near the run, so that a building-sized map does not shrink it to a dot.
  Vec2 lo = truth.points.front(), hi = lo;
  for (const auto& p : truth.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  std::vector<Segment> walls;
  for (const auto& w : map.walls())
    if (distancePointToSegment((lo + hi) / 2, w) < (hi - lo).norm() / 2 + 5.0) walls.push_back(w);
  writeSvg(path, title,
           {Panel{"trajectory", "x (m)", "y (m)", {est, truth}, walls, true},  // the true line over the dots
            Panel{"error over time", "t (s)", "error", {pos, head}, {}, false}});
}

// True when, after the localizer noticed the kidnap (or, without an initial pose, at any time),
// it claimed state ok while farther than kDivergence from the truth: it accepted a wrong pose.
bool acceptedWrong(const RunResult& run) {
  const TimeMs from = run.kidnapped_at.value_or(0);
  bool noticed = false;
  for (const auto& s : run.samples) {
    if (s.t < from) continue;
    noticed = noticed || s.state != LocalizationState::Ok;
    if (noticed && s.state == LocalizationState::Ok &&
        std::hypot(s.truth.x - s.estimate.x, s.truth.y - s.estimate.y) > kDivergence)
      return true;
  }
  return false;
}

void summarize(const std::string& tag, const char* what, int recovered, int runs, int within5, int wrong,
               const std::vector<double>& recovery, const std::vector<double>& scan_ms) {
  double mean = 0.0;
  for (double t : recovery) mean += t;
  std::printf(
      "[%s] %s: recovered %d/%d (within 5 s: %d), accepted a wrong pose in %d, time to recover mean "
      "%.2f s, median %.2f s, max %.2f s; time per scan meanwhile p95 %.1f ms, max %.1f ms\n",
      tag.c_str(), what, recovered, runs, within5, wrong, recovery.empty() ? 0.0 : mean / recovery.size(),
      percentile(recovery, 0.5), percentile(recovery, 1.0), percentile(scan_ms, 0.95), percentile(scan_ms, 1.0));
}

void benchmarkMap(const Map& map, const std::string& tag, int runs, int kidnap_runs, int global_runs, TimeMs duration,
                  const std::filesystem::path& out) {
  double sq_pos = 0.0, sq_head = 0.0, worst = 0.0, travelled = 0.0;
  std::size_t not_ok = 0;
  std::size_t n = 0;
  int diverged = 0;
  std::vector<double> times;
  for (int r = 0; r < runs; ++r) {
    RunConfig config;
    config.seed = static_cast<std::uint64_t>(r + 1);
    config.duration = duration;
    const auto run = simulateRun(map, config);
    bool lost = false;
    for (std::size_t i = 1; i < run.samples.size(); ++i)
      travelled += (run.samples[i].truth.position() - run.samples[i - 1].truth.position()).norm();
    for (const auto& s : run.samples) {
      const double e = std::hypot(s.truth.x - s.estimate.x, s.truth.y - s.estimate.y);
      const double h = normalizeAngle(s.truth.theta - s.estimate.theta);
      sq_pos += e * e;
      sq_head += h * h;
      worst = std::max(worst, e);
      lost = lost || e > kDivergence;
      times.push_back(s.scan_ms);
      not_ok += s.state != LocalizationState::Ok ? 1 : 0;
      ++n;
    }
    diverged += lost ? 1 : 0;
    if (r == 0) picture(map, run, out / ("localization_" + tag + ".svg"), "Localization on " + map.name() + ", seed 1");
  }
  std::printf("[%s] path length per run: mean %.1f m; scans not in state ok: %zu\n", tag.c_str(), travelled / runs,
              not_ok);
  std::printf("[%s] %d runs x %.0f s, %zu scans: RMSE %.2f cm, %.3f deg; worst %.2f cm; diverged %d/%d\n", tag.c_str(),
              runs, static_cast<double>(duration) / 1000.0, n, 100.0 * std::sqrt(sq_pos / n),
              kRad2Deg * std::sqrt(sq_head / n), 100.0 * worst, diverged, runs);
  double mean = 0.0;
  for (double t : times) mean += t;
  std::printf("[%s] time per scan: mean %.2f ms, median %.2f ms, p95 %.2f ms, p99 %.2f ms, max %.2f ms\n", tag.c_str(),
              mean / static_cast<double>(times.size()), percentile(times, 0.5), percentile(times, 0.95),
              percentile(times, 0.99), percentile(times, 1.0));

  int recovered = 0, within5 = 0, wrong = 0;
  std::vector<double> recovery;
  std::vector<double> kidnap_times;
  for (int r = 0; r < kidnap_runs; ++r) {
    RunConfig config;
    config.seed = static_cast<std::uint64_t>(1000 + r);
    config.duration = 25 * kSecondMs;
    config.kidnap_at = 10 * kSecondMs;
    const auto run = simulateRun(map, config);
    if (run.recovered_after) {
      ++recovered;
      recovery.push_back(static_cast<double>(*run.recovered_after) / 1000.0);
      within5 += *run.recovered_after <= 5 * kSecondMs ? 1 : 0;
    }
    wrong += acceptedWrong(run) ? 1 : 0;
    for (const auto& s : run.samples)
      if (s.t > *run.kidnapped_at) kidnap_times.push_back(s.scan_ms);
    if (r == 0)
      picture(map, run, out / ("localization_" + tag + "_kidnap.svg"),
              "Kidnap 1 m / 30 deg at t = 10 s on " + map.name());
  }
  summarize(tag, "kidnap 1 m / 30 deg", recovered, kidnap_runs, within5, wrong, recovery, kidnap_times);

  // Without an initial pose: the whole-floor search, a slice per scan.
  recovered = within5 = wrong = 0;
  recovery.clear();
  kidnap_times.clear();
  for (int r = 0; r < global_runs; ++r) {
    RunConfig config;
    config.seed = static_cast<std::uint64_t>(2000 + r);
    config.duration = 20 * kSecondMs;
    config.known_start = false;
    const auto run = simulateRun(map, config);
    if (run.recovered_after) {
      ++recovered;
      recovery.push_back(static_cast<double>(*run.recovered_after) / 1000.0);
      within5 += *run.recovered_after <= 5 * kSecondMs ? 1 : 0;
    }
    wrong += acceptedWrong(run) ? 1 : 0;
    for (const auto& s : run.samples) kidnap_times.push_back(s.scan_ms);
  }
  summarize(tag, "no initial pose (whole floor)", recovered, global_runs, within5, wrong, recovery, kidnap_times);
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // lines appear as each part finishes
  CLI::App app{"Localization in simulation"};
  int runs = 100, kidnap_runs = 20, global_runs = 10;
  double seconds = 30.0;
  std::string out = ".";
  std::string maps = "default,synthetic,ghc4";
  app.add_option("--runs", runs, "seeded runs per map");
  app.add_option("--kidnap-runs", kidnap_runs, "seeded kidnap runs per map");
  app.add_option("--global-runs", global_runs, "seeded runs per map without an initial pose");
  app.add_option("--seconds", seconds, "simulated seconds per run");
  app.add_option("--out", out, "folder for the pictures");
  app.add_option("--maps", maps,
                 "comma-separated: default (deploy/maps/office_floor.yaml), synthetic "
                 "(the tests' office floor), ghc4");
  CLI11_PARSE(app, argc, argv);
  std::error_code made;
  std::filesystem::create_directories(out, made);
  if (made) {
    std::fprintf(stderr, "localization_sim_bench: cannot create --out folder '%s': %s\n", out.c_str(),
                 made.message().c_str());
    return 2;
  }
  const auto duration = static_cast<TimeMs>(seconds * 1000.0);
  auto run = [&](const std::string& tag, const MapLoadResult& loaded) {
    if (maps.find(tag) == std::string::npos) return;
    if (const auto* error = std::get_if<MapError>(&loaded)) {
      std::printf("[%s] skipped: %s\n", tag.c_str(), error->message().c_str());
      return;
    }
    benchmarkMap(std::get<Map>(loaded), tag, runs, kidnap_runs, global_runs, duration, out);
  };
  run("default", loadMap(defaultMapPath()));
  run("synthetic", testkit::officeFloor());
  const std::filesystem::path ghc4 = "/work/shared/data/maps/ghc4/GHC4_vector.txt";
  if (std::filesystem::exists(ghc4))
    run("ghc4", loadVectorMap(ghc4));
  else
    std::printf("[ghc4] skipped: %s not found\n", ghc4.c_str());
  return 0;
}
