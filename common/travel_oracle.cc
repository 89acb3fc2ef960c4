#include "common/travel_oracle.h"

#include "common/wall_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <queue>
#include <stdexcept>

namespace cobot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;
// Nodes sit this much beyond the clearance so that edges between them pass the >= test.
constexpr double kNodeMargin = 1e-3;
constexpr double kMaxCornerStep = kPi / 16;  // widest angle one polygon side of a corner covers
constexpr double kMinConvexity = 1e-3;       // free sectors narrower than pi + this are not corners
constexpr double kJoinTolerance = 1e-6;      // wall ends this close are the same point
constexpr double kCellSize = 1.0;            // of the wall grid, metres

struct Node {
  Vec2 at;
  Vec2 normal{0, 0};     // away from the corner it rounds; zero for places (no tangency rule)
  double tangent = 1.0;  // |cos| allowed between an edge and the normal
};

}  // namespace

struct TravelOracle::Impl {
  Map map;
  TravelOptions options;
  WallGrid grid;
  std::vector<Node> nodes;
  std::vector<std::uint32_t> edgeStart, edgeTo;  // adjacency (CSR)
  std::vector<double> edgeLength;
  std::vector<std::optional<std::uint32_t>> placeNode;
  std::vector<double> placeDist;  // row-major, kInf when unreachable

  Impl(const Map& m, TravelOptions o) : map(m), options(o), grid(map.walls(), kCellSize) {}

  bool pointFree(const Vec2& p) const { return grid.clearance(p, options.clearance) >= options.clearance; }
  bool segmentFree(const Vec2& a, const Vec2& b) const { return grid.isMotionFree(a, b, options.clearance); }

  // A shortest path bends at a corner node only along lines that touch the rounded corner there,
  // so other edges are never needed; this prunes most pairs before the clearance test.
  static bool tangentAt(const Node& n, const Vec2& other) {
    if (n.normal.isZero()) return true;
    const Vec2 d = other - n.at;
    const double along = d.dot(n.normal), tolerance = n.tangent + 1e-9;
    return along * along <= tolerance * tolerance * d.squaredNorm();
  }

  bool connects(const Node& u, const Vec2& p) const { return tangentAt(u, p) && segmentFree(u.at, p); }

  void buildNodes() {
    const auto& walls = map.walls();
    std::map<std::pair<long long, long long>, Vec2> ends;
    for (const auto& w : walls)
      for (const Vec2& p : {w.a, w.b})
        ends.emplace(std::make_pair(std::llround(p.x() / kJoinTolerance), std::llround(p.y() / kJoinTolerance)), p);
    const double reach = options.clearance + kNodeMargin;
    for (const auto& [key, p] : ends) {
      std::vector<double> dirs;  // directions of the walls leaving p
      grid.forWallsNear(p, kJoinTolerance, [&](std::uint32_t i) {
        const Segment& w = walls[i];
        if (distancePointToSegment(p, w) > kJoinTolerance) return true;
        const Vec2 along = w.b - w.a;
        const bool atA = (p - w.a).norm() <= kJoinTolerance, atB = (p - w.b).norm() <= kJoinTolerance;
        if (!atB) dirs.push_back(std::atan2(along.y(), along.x()));
        if (!atA) dirs.push_back(std::atan2(-along.y(), -along.x()));
        return true;
      });
      // The grid hands a wall over once per cell it shares with p's neighbourhood.
      std::sort(dirs.begin(), dirs.end());
      dirs.erase(std::unique(dirs.begin(), dirs.end()), dirs.end());
      for (std::size_t i = 0; i < dirs.size(); ++i) {
        const double from = dirs[i];
        const double gap = (i + 1 < dirs.size() ? dirs[i + 1] : dirs[0] + 2 * kPi) - from;
        const double span = gap - kPi;  // free directions not covered by the two walls' sides
        if (span <= kMinConvexity) continue;
        const int sides = static_cast<int>(std::ceil(span / kMaxCornerStep));
        const double step = span / sides;
        const double radius = reach / std::cos(step / 2);
        for (int k = 0; k <= sides; ++k) {
          const double theta = from + kPi / 2 + k * step;
          const Vec2 normal(std::cos(theta), std::sin(theta));
          const Vec2 at = p + radius * normal;
          if (pointFree(at)) nodes.push_back({at, normal, std::sin(step / 2)});
        }
      }
    }
  }

  void buildEdges() {
    std::vector<std::vector<std::uint32_t>> adj(nodes.size());
    for (std::uint32_t i = 0; i < nodes.size(); ++i)
      for (std::uint32_t j = i + 1; j < nodes.size(); ++j) {
        if (!tangentAt(nodes[i], nodes[j].at) || !tangentAt(nodes[j], nodes[i].at)) continue;
        if (!segmentFree(nodes[i].at, nodes[j].at)) continue;
        adj[i].push_back(j);
        adj[j].push_back(i);
      }
    edgeStart.push_back(0);
    for (std::uint32_t i = 0; i < nodes.size(); ++i) {
      for (std::uint32_t j : adj[i]) {
        edgeTo.push_back(j);
        edgeLength.push_back((nodes[i].at - nodes[j].at).norm());
      }
      edgeStart.push_back(static_cast<std::uint32_t>(edgeTo.size()));
    }
  }

  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  struct Search {
    std::vector<double> g;              // path length from the sources
    std::vector<std::uint32_t> parent;  // kNone at a source
    std::uint32_t last = kNone;         // the node the best path to the goal leaves from
  };

  // Dijkstra from `sources` (node, initial length); with a goal, A* towards it, where toGoal[u]
  // is the length of node u's direct segment to the goal (kInf if it has none).
  Search search(const std::vector<std::pair<std::uint32_t, double>>& sources, const Vec2* goal,
                const std::vector<double>& toGoal) const {
    Search out{std::vector<double>(nodes.size(), kInf), std::vector<std::uint32_t>(nodes.size(), kNone)};
    // The straight-line distance to the goal never overestimates, so A* stays exact.
    auto h = [&](std::uint32_t u) { return goal ? (nodes[u].at - *goal).norm() : 0.0; };
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    for (const auto& [u, d] : sources) {
      out.g[u] = d;
      open.emplace(d + h(u), u);
    }
    double best = kInf;
    while (!open.empty()) {
      const auto [f, u] = open.top();
      open.pop();
      if (goal && f >= best) break;
      if (f > out.g[u] + h(u) + 1e-12) continue;
      if (goal && out.g[u] + toGoal[u] < best) {
        best = out.g[u] + toGoal[u];
        out.last = u;
      }
      for (std::uint32_t e = edgeStart[u]; e < edgeStart[u + 1]; ++e) {
        const std::uint32_t v = edgeTo[e];
        const double nd = out.g[u] + edgeLength[e];
        if (nd < out.g[v]) {
          out.g[v] = nd;
          out.parent[v] = u;
          open.emplace(nd + h(v), v);
        }
      }
    }
    return out;
  }

  std::vector<double> distancesFrom(std::uint32_t source) const { return search({{source, 0.0}}, nullptr, {}).g; }

  std::optional<std::vector<Vec2>> shortest(const Vec2& a, const Vec2& b) const {
    if (!pointFree(a) || !pointFree(b)) return std::nullopt;
    if (segmentFree(a, b)) return std::vector<Vec2>{a, b};
    std::vector<std::pair<std::uint32_t, double>> sources;
    std::vector<double> toB(nodes.size(), kInf);
    for (std::uint32_t u = 0; u < nodes.size(); ++u) {
      if (connects(nodes[u], a)) sources.emplace_back(u, (nodes[u].at - a).norm());
      if (connects(nodes[u], b)) toB[u] = (nodes[u].at - b).norm();
    }
    const Search found = search(sources, &b, toB);
    if (found.last == kNone) return std::nullopt;
    std::vector<Vec2> path{b};
    for (std::uint32_t u = found.last; u != kNone; u = found.parent[u]) path.push_back(nodes[u].at);
    path.push_back(a);
    std::reverse(path.begin(), path.end());
    // A place node can coincide with an end point.
    path.erase(
        std::unique(path.begin(), path.end(), [](const Vec2& p, const Vec2& q) { return (p - q).norm() < 1e-12; }),
        path.end());
    if (path.size() == 1) path.push_back(b);
    return path;
  }
};

TravelOracle::TravelOracle(const Map& map, TravelOptions options) {
  if (!(options.clearance >= 0.0)) throw std::invalid_argument("travel clearance must not be negative");
  if (!(options.speed > 0.0)) throw std::invalid_argument("travel speed must be positive");
  impl_ = std::make_unique<Impl>(map, options);
  Impl& m = *impl_;
  m.buildNodes();
  const auto& places = m.map.places();
  for (const auto& p : places) {
    if (m.pointFree(p.pose.position())) {
      m.placeNode.push_back(static_cast<std::uint32_t>(m.nodes.size()));
      m.nodes.push_back({p.pose.position()});
    } else {
      m.placeNode.push_back(std::nullopt);
    }
  }
  m.buildEdges();
  const std::size_t n = places.size();
  m.placeDist.assign(n * n, kInf);
  for (std::size_t i = 0; i < n; ++i) {
    if (!m.placeNode[i]) continue;
    const std::vector<double> g = m.distancesFrom(*m.placeNode[i]);
    m.placeDist[i * n + i] = 0.0;
    // One run per pair (the earlier index's), so that the table is exactly symmetric.
    for (std::size_t j = i + 1; j < n; ++j)
      if (m.placeNode[j]) m.placeDist[i * n + j] = m.placeDist[j * n + i] = g[*m.placeNode[j]];
  }
}

TravelOracle::~TravelOracle() = default;
TravelOracle::TravelOracle(TravelOracle&&) noexcept = default;
TravelOracle& TravelOracle::operator=(TravelOracle&&) noexcept = default;

const TravelOptions& TravelOracle::options() const { return impl_->options; }
const Map& TravelOracle::map() const { return impl_->map; }

std::optional<std::vector<Vec2>> TravelOracle::path(const Vec2& a, const Vec2& b) const {
  return impl_->shortest(a, b);
}

std::optional<double> TravelOracle::distance(const Vec2& a, const Vec2& b) const {
  const auto p = path(a, b);
  if (!p) return std::nullopt;
  double length = 0.0;
  for (std::size_t i = 1; i < p->size(); ++i) length += ((*p)[i] - (*p)[i - 1]).norm();
  return length;
}

std::optional<double> TravelOracle::placeDistance(std::size_t from, std::size_t to) const {
  const std::size_t n = impl_->map.places().size();
  if (from >= n || to >= n) return std::nullopt;
  const double d = impl_->placeDist[from * n + to];
  if (d == kInf) return std::nullopt;
  return d;
}

namespace {
std::optional<TimeMs> timeFor(std::optional<double> distance, double speed) {
  if (!distance) return std::nullopt;
  return static_cast<TimeMs>(std::ceil(*distance / speed * 1000.0));
}
}  // namespace

std::optional<TimeMs> TravelOracle::travelTime(const Vec2& a, const Vec2& b) const {
  return timeFor(distance(a, b), impl_->options.speed);
}

std::optional<TimeMs> TravelOracle::travelTimeFromRobot(const Vec2& robot, const Vec2& to, double reach) const {
  const auto start = impl_->grid.nearestInSight(robot, reach, [&](const Vec2& q) { return impl_->pointFree(q); });
  if (!start) return std::nullopt;
  const auto rest = distance(*start, to);
  if (!rest) return std::nullopt;
  return timeFor(*rest + (*start - robot).norm(), impl_->options.speed);
}

std::optional<TimeMs> TravelOracle::placeTravelTime(std::size_t from, std::size_t to) const {
  return timeFor(placeDistance(from, to), impl_->options.speed);
}

std::optional<std::vector<Vec2>> TravelOracle::placePath(std::size_t from, std::size_t to) const {
  const auto& places = impl_->map.places();
  if (from >= places.size() || to >= places.size()) return std::nullopt;
  return path(places[from].pose.position(), places[to].pose.position());
}

bool TravelOracle::isFree(const Vec2& p) const { return impl_->pointFree(p); }
bool TravelOracle::isFree(const Vec2& a, const Vec2& b) const { return impl_->segmentFree(a, b); }

std::size_t TravelOracle::graphNodes() const { return impl_->nodes.size(); }
std::size_t TravelOracle::graphEdges() const { return impl_->edgeTo.size() / 2; }

}  // namespace cobot
