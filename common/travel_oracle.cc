#include "common/travel_oracle.h"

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
constexpr double kMinConvexity = 1e-3;      // free sectors narrower than pi + this are not corners
constexpr double kJoinTolerance = 1e-6;     // wall ends this close are the same point
constexpr double kCellSize = 1.0;

// Uniform grid of walls. A wall is listed in every cell its bounding box, grown by the clearance,
// touches, so any wall within the clearance of a point is listed in that point's cell: a segment
// only needs the cells it passes through.
class WallGrid {
 public:
  WallGrid(const std::vector<Segment>& walls, double reach) {
    if (walls.empty()) return;
    const double grow = reach + 0.01 * kCellSize;
    Vec2 lo = walls[0].a, hi = walls[0].a;
    for (const auto& w : walls) {
      lo = lo.cwiseMin(w.a).cwiseMin(w.b);
      hi = hi.cwiseMax(w.a).cwiseMax(w.b);
    }
    origin_ = lo - Vec2(grow + kCellSize, grow + kCellSize);
    nx_ = static_cast<int>(std::ceil((hi.x() - origin_.x() + grow + kCellSize) / kCellSize));
    ny_ = static_cast<int>(std::ceil((hi.y() - origin_.y() + grow + kCellSize) / kCellSize));
    std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx_) * ny_);
    for (std::uint32_t i = 0; i < walls.size(); ++i) {
      const Vec2 a = walls[i].a.cwiseMin(walls[i].b) - Vec2(grow, grow);
      const Vec2 b = walls[i].a.cwiseMax(walls[i].b) + Vec2(grow, grow);
      for (int y = cellY(a.y()); y <= cellY(b.y()); ++y)
        for (int x = cellX(a.x()); x <= cellX(b.x()); ++x) cells[index(x, y)].push_back(i);
    }
    start_.push_back(0);
    for (const auto& c : cells) {
      ids_.insert(ids_.end(), c.begin(), c.end());
      start_.push_back(static_cast<std::uint32_t>(ids_.size()));
    }
  }

  // Calls visit(wall index) for the walls listed in the cells of p; stops when visit returns true.
  template <class Visit>
  bool anyNear(const Vec2& p, Visit visit) const {
    const int x = cellX(p.x()), y = cellY(p.y());
    if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return false;
    return anyInCell(x, y, visit);
  }

  // Same along the segment a-b (cells visited from a towards b, so blocked edges end early).
  template <class Visit>
  bool anyAlong(const Vec2& a, const Vec2& b, Visit visit) const {
    if (nx_ == 0) return false;
    const Vec2 d = b - a;
    // Clip to the grid: outside it no wall is near.
    double t0 = 0.0, t1 = 1.0;
    const Vec2 lo = origin_, hi = origin_ + Vec2(nx_ * kCellSize, ny_ * kCellSize);
    for (int k = 0; k < 2; ++k) {
      if (std::abs(d[k]) < 1e-15) {
        if (a[k] < lo[k] || a[k] > hi[k]) return false;
        continue;
      }
      double ta = (lo[k] - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 > t1) return false;
    const Vec2 p = a + t0 * d, q = a + t1 * d;
    int x = std::clamp(cellX(p.x()), 0, nx_ - 1), y = std::clamp(cellY(p.y()), 0, ny_ - 1);
    const int ex = std::clamp(cellX(q.x()), 0, nx_ - 1), ey = std::clamp(cellY(q.y()), 0, ny_ - 1);
    const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
    auto firstCrossing = [&](int k, int cell, int s) {
      if (std::abs(d[k]) < 1e-15) return kInf;
      const double boundary = origin_[k] + (cell + (s > 0 ? 1 : 0)) * kCellSize;
      return (boundary - a[k]) / d[k];
    };
    double tx = firstCrossing(0, x, sx), ty = firstCrossing(1, y, sy);
    const double dtx = std::abs(d.x()) < 1e-15 ? kInf : kCellSize / std::abs(d.x());
    const double dty = std::abs(d.y()) < 1e-15 ? kInf : kCellSize / std::abs(d.y());
    for (int steps = std::abs(ex - x) + std::abs(ey - y); ; --steps) {
      if (anyInCell(x, y, visit)) return true;
      if (steps <= 0) return false;
      if (tx < ty) {
        x += sx;
        tx += dtx;
      } else {
        y += sy;
        ty += dty;
      }
      if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return false;
    }
  }

 private:
  int cellX(double v) const { return static_cast<int>(std::floor((v - origin_.x()) / kCellSize)); }
  int cellY(double v) const { return static_cast<int>(std::floor((v - origin_.y()) / kCellSize)); }
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * nx_ + x; }

  template <class Visit>
  bool anyInCell(int x, int y, Visit& visit) const {
    const std::size_t c = index(x, y);
    for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k)
      if (visit(ids_[k])) return true;
    return false;
  }

  Vec2 origin_{0, 0};
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_, ids_;
};

struct Node {
  Vec2 at;
  Vec2 normal{0, 0};  // away from the corner it rounds; zero for places (no tangency rule)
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

  Impl(const Map& m, TravelOptions o) : map(m), options(o), grid(map.walls(), o.clearance) {}

  bool pointFree(const Vec2& p) const {
    const double c = options.clearance;
    return !grid.anyNear(p, [&](std::uint32_t w) {
      return distancePointToSegment(p, map.walls()[w]) < c;
    });
  }

  bool segmentFree(const Vec2& a, const Vec2& b) const {
    const Segment s{a, b};
    const double c = options.clearance;
    return !grid.anyAlong(a, b, [&](std::uint32_t w) {
      return distanceSegmentToSegment(s, map.walls()[w]) < c;
    });
  }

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
      grid.anyNear(p, [&](std::uint32_t i) {
        const Segment& w = walls[i];
        if (distancePointToSegment(p, w) > kJoinTolerance) return false;
        const Vec2 along = w.b - w.a;
        const bool atA = (p - w.a).norm() <= kJoinTolerance, atB = (p - w.b).norm() <= kJoinTolerance;
        if (!atB) dirs.push_back(std::atan2(along.y(), along.x()));
        if (!atA) dirs.push_back(std::atan2(-along.y(), -along.x()));
        return false;
      });
      std::sort(dirs.begin(), dirs.end());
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
    path.erase(std::unique(path.begin(), path.end(),
                           [](const Vec2& p, const Vec2& q) { return (p - q).norm() < 1e-12; }),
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
