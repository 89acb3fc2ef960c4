// Travel-time oracle: the shortest collision-free path between places or poses on the map,
// keeping the robot's clearance from every wall, and its length divided by the robot's
// nominal speed. All pairs of places are computed at construction. The scheduler (server)
// and the robots (ETA) both use it, so they agree on travel times.
//
// Method: a visibility graph over points offset by the clearance (plus 1 mm) around the convex
// wall ends and corners; an edge is a straight segment at least `clearance` from every wall.
// Round corners are approximated by polygons circumscribing the clearance circle (at most 11.25
// degrees per side), so a path is a little longer than the exact optimum (on the default map at
// most 0.06%, 0.02% on average, against 2.8-degree polygons) and never closer than `clearance`
// to a wall. A query point that is itself closer than `clearance` to a wall has no path
// (nullopt), nor has a point in a region closed off by walls. The oracle keeps its own copy of
// the map. All const member functions may be called concurrently.
#pragma once

#include "common/geometry.h"
#include "common/map.h"
#include "common/time.h"

#include <memory>
#include <optional>
#include <vector>

namespace cobot {

struct TravelOptions {
  double clearance = 0.35;  // metres kept from every wall (robot radius + margin)
  double speed = 0.5;       // nominal speed, m/s
};

class TravelOracle {
 public:
  // Throws std::invalid_argument for a negative clearance or a non-positive speed.
  TravelOracle(const Map& map, TravelOptions options = {});
  ~TravelOracle();
  TravelOracle(TravelOracle&&) noexcept;
  TravelOracle& operator=(TravelOracle&&) noexcept;

  const TravelOptions& options() const;
  const Map& map() const;

  // Shortest path a -> b (polyline including both ends) or nullopt if none keeps clearance.
  std::optional<std::vector<Vec2>> path(const Vec2& a, const Vec2& b) const;
  std::optional<double> distance(const Vec2& a, const Vec2& b) const;
  // Between places, by index in map().places(): precomputed, O(1).
  std::optional<double> placeDistance(std::size_t from, std::size_t to) const;
  // Travel time at the nominal speed, rounded up to whole ms.
  std::optional<TimeMs> travelTime(const Vec2& a, const Vec2& b) const;
  std::optional<TimeMs> placeTravelTime(std::size_t from, std::size_t to) const;
  // Travel time from where a robot stands to `to`. A robot may stand a little closer to a wall
  // than the clearance (turning through a door, a pose estimate a few centimetres off), where
  // travelTime() finds no path: then the path starts at the nearest point within `reach` that
  // keeps the clearance and is in sight, and the step to it is added.
  std::optional<TimeMs> travelTimeFromRobot(const Vec2& robot, const Vec2& to, double reach = 0.6) const;
  // path() between two places' poses (not precomputed).
  std::optional<std::vector<Vec2>> placePath(std::size_t from, std::size_t to) const;

  // Whether a point (a segment) keeps the clearance from every wall.
  bool isFree(const Vec2& p) const;
  bool isFree(const Vec2& a, const Vec2& b) const;

  // Size of the visibility graph (for benchmarks and reports).
  std::size_t graphNodes() const;
  std::size_t graphEdges() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot
