// Travel-time oracle: the shortest collision-free path between places or poses on the map,
// keeping the robot's clearance from every wall, and its length divided by the robot's
// nominal speed. All pairs of places are computed at construction. The scheduler (server)
// and the robots (ETA) both use it, so they agree on travel times.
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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot
