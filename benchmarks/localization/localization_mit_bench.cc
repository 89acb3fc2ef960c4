// Scan-to-scan matching on the real MIT CSAIL laser log (Kuemmerle et al. 2009): wheel
// odometry corrected by matching each scan point-to-line against a recent keyframe scan, and
// the relative translational and rotational errors against the dataset's relations, beside raw
// odometry's. Writes a picture (trajectories; error per relation). Skips when the data is absent.
// Usage: localization_mit_bench [--data DIR] [--out DIR]
#include "benchmarks/localization/cpu_time.h"
#include "benchmarks/localization/svg_plot.h"
#include "robot/localization/scan.h"
#include "robot/localization/scan_odometry.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

using namespace cobot;
using namespace cobot::localization;
using namespace cobot::localization::bench;

namespace {

constexpr double kRad2Deg = 180.0 / std::numbers::pi;

struct LogScan {
  double stamp = 0.0;  // ipc_timestamp, seconds
  Pose2 odom;
  ScanData scan;
};

struct Relation {
  double t1 = 0.0, t2 = 0.0;
  Pose2 motion;
};

std::vector<LogScan> readLog(const std::filesystem::path& path) {
  std::vector<LogScan> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string kind;
    int n = 0;
    if (!(s >> kind) || kind != "FLASER" || !(s >> n) || n <= 0) continue;
    LogScan l;
    l.scan.ranges.resize(n);
    for (auto& r : l.scan.ranges) s >> r;
    Pose2 pose;
    s >> pose.x >> pose.y >> pose.theta >> l.odom.x >> l.odom.y >> l.odom.theta >> l.stamp;
    if (!s) continue;
    // 180 degrees over n beams, from the right; 81.91 m means no return.
    l.scan.angle_min = -std::numbers::pi / 2;
    l.scan.angle_increment = std::numbers::pi / (n - 1);
    l.scan.range_max = 80.0;
    l.scan.stamp = static_cast<TimeMs>(std::llround(l.stamp * 1000.0));
    out.push_back(std::move(l));
  }
  return out;
}

std::vector<Relation> readRelations(const std::filesystem::path& path) {
  std::vector<Relation> out;
  std::ifstream in(path);
  Relation r;
  double z, roll, pitch;
  while (in >> r.t1 >> r.t2 >> r.motion.x >> r.motion.y >> z >> roll >> pitch >> r.motion.theta) out.push_back(r);
  return out;
}

// The scan nearest in time to t (the relations keep fewer decimals than the log).
std::optional<std::size_t> scanAt(const std::vector<LogScan>& log, double t) {
  auto it = std::lower_bound(log.begin(), log.end(), t, [](const LogScan& l, double v) { return l.stamp < v; });
  std::optional<std::size_t> best;
  for (auto c : {it, it == log.begin() ? it : std::prev(it)})
    if (c != log.end() && std::abs(c->stamp - t) < 1e-3) best = static_cast<std::size_t>(c - log.begin());
  return best;
}

struct Stats {
  double mean = 0, std = 0, max = 0;
};

Stats stats(const std::vector<double>& v) {
  Stats s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x, s.max = std::max(s.max, x);
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.std += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(s.std / static_cast<double>(v.size()));
  return s;
}

struct Errors {
  std::vector<double> trans, rot;
};

Errors relationErrors(const std::vector<Pose2>& poses, const std::vector<LogScan>& log,
                      const std::vector<Relation>& relations, double max_gap) {
  Errors e;
  for (const auto& r : relations) {
    if (r.t2 - r.t1 > max_gap) continue;
    const auto i = scanAt(log, r.t1), j = scanAt(log, r.t2);
    if (!i || !j) continue;
    const Pose2 err = between(r.motion, between(poses[*i], poses[*j]));
    e.trans.push_back(std::hypot(err.x, err.y));
    e.rot.push_back(std::abs(err.theta));
  }
  return e;
}

void report(const char* name, const Errors& e) {
  const Stats t = stats(e.trans), r = stats(e.rot);
  std::printf("  %-32s %5zu relations: trans %.4f +- %.4f m (max %.3f), rot %.3f +- %.3f deg (max %.2f)\n", name,
              e.trans.size(), t.mean, t.std, t.max, kRad2Deg * r.mean, kRad2Deg * r.std, kRad2Deg * r.max);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Scan-to-scan matching on the MIT CSAIL log"};
  std::string data = "/work/shared/data/laser", out = ".";
  app.add_option("--data", data, "folder with mit-csail.clf and mit-csail.relations");
  app.add_option("--out", out, "folder for the picture");
  CLI11_PARSE(app, argc, argv);
  const std::filesystem::path clf = std::filesystem::path(data) / "mit-csail.clf";
  const std::filesystem::path rel = std::filesystem::path(data) / "mit-csail.relations";
  if (!std::filesystem::exists(clf) || !std::filesystem::exists(rel)) {
    std::printf("skipped: %s or %s not found\n", clf.c_str(), rel.c_str());
    return 0;
  }
  const auto log = readLog(clf);
  const auto relations = readRelations(rel);
  std::printf("MIT CSAIL: %zu scans, %zu relations\n", log.size(), relations.size());

  std::vector<Pose2> odometry;
  for (const auto& l : log) odometry.push_back(between(log.front().odom, l.odom));
  // How often a short relation's translation is the log's odometry to the millimetre: then the
  // relations carry the odometry's own quantisation, and no scan matcher can agree to a few mm.
  const Errors raw_short = relationErrors(odometry, log, relations, 2.0);
  const auto exact = std::count_if(raw_short.trans.begin(), raw_short.trans.end(), [](double e) { return e < 0.001; });
  std::printf("short relations whose translation equals raw odometry within 1 mm: %zu of %zu\n",
              static_cast<std::size_t>(exact), raw_short.trans.size());

  struct Variant {
    const char* name;
    double keyframe_distance;
  };
  std::vector<Pose2> best;
  for (const Variant v :
       {Variant{"scan-to-scan (consecutive)", 0.0}, Variant{"scan-to-keyframe (0.3 m / 10 deg)", 0.3}}) {
    ScanOdometryOptions options;
    options.keyframe_distance = v.keyframe_distance;
    options.keyframe_angle = v.keyframe_distance > 0 ? 0.17 : 0.0;
    ScanOdometry so(options);
    std::vector<Pose2> poses;
    std::vector<double> ms;
    int fallbacks = 0;
    for (const auto& l : log) {
      const auto points = scanPoints(l.scan, Pose2{});
      const double start = threadCpuMs();
      poses.push_back(so.add(points, l.odom));
      ms.push_back(threadCpuMs() - start);
      fallbacks += poses.size() > 1 && !so.lastQuality() ? 1 : 0;
    }
    const Stats t = stats(ms);
    std::printf("%s: %.2f ms CPU per scan (max %.1f), %d scans fell back to odometry\n", v.name, t.mean, t.max,
                fallbacks);
    for (double gap : {1e9, 2.0}) {
      std::printf(" relations %s:\n", gap > 1e8 ? "all" : "with t2 - t1 < 2 s");
      report(v.name, relationErrors(poses, log, relations, gap));
      report("raw odometry", relationErrors(odometry, log, relations, gap));
    }
    if (v.keyframe_distance > 0) best = poses;
  }

  // Picture: the two trajectories, and the error per relation over time.
  Series odo{"raw odometry", "#7f7f7f", {}}, sm{"scan-to-keyframe", "#d62728", {}};
  for (std::size_t i = 0; i < log.size(); ++i) {
    odo.points.emplace_back(odometry[i].x, odometry[i].y);
    sm.points.emplace_back(best[i].x, best[i].y);
  }
  Series e_sm{"scan-to-keyframe (cm)", "#d62728", {}, true}, e_odo{"raw odometry (cm)", "#7f7f7f", {}, true};
  for (const auto& r : relations) {
    if (r.t2 - r.t1 > 2.0) continue;
    const auto i = scanAt(log, r.t1), j = scanAt(log, r.t2);
    if (!i || !j) continue;
    const double t = r.t1 - log.front().stamp;
    const Pose2 a = between(r.motion, between(best[*i], best[*j]));
    const Pose2 b = between(r.motion, between(odometry[*i], odometry[*j]));
    e_sm.points.emplace_back(t, 100.0 * std::hypot(a.x, a.y));
    e_odo.points.emplace_back(t, 100.0 * std::hypot(b.x, b.y));
  }
  writeSvg(
      std::filesystem::path(out) / "localization_mit_csail.svg", "MIT CSAIL log: scan matching vs raw odometry",
      {Panel{"trajectories (no ground truth trajectory)", "x (m)", "y (m)", {odo, sm}, {}, true},
       Panel{"translational error per relation (t2 - t1 < 2 s)", "t1 (s)", "error (cm)", {e_odo, e_sm}, {}, false}});
  return 0;
}
