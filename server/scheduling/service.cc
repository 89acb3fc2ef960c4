#include "server/scheduling/service.h"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>

namespace cobot::scheduling {

void ServiceTimes::validate() const {
  for (TimeMs t : {ask, load, unload, speak, telepresence}) {
    if (t < 0) throw std::invalid_argument("ServiceTimes: negative service time");
  }
}

std::variant<Block, std::string> bestStopOrder(const std::vector<Stop>& stops, const TravelFunction& travel) {
  const std::size_t n = stops.size();
  if (n == 0) return std::string("no stops");
  if (n > kMaxStops) return "more than " + std::to_string(kMaxStops) + " stops";

  // required[k]: stops that must come before stop k (the pickups of its object).
  std::vector<unsigned> required(n, 0);
  std::map<std::string, std::vector<std::size_t>> pickups;
  for (std::size_t k = 0; k < n; ++k) {
    if (stops[k].action == StopAction::Pickup) pickups[stops[k].object].push_back(k);
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (stops[k].action != StopAction::Dropoff) continue;
    auto it = pickups.find(stops[k].object);
    if (it == pickups.end()) continue;
    for (std::size_t p : it->second) required[k] |= 1u << p;
  }

  std::vector<std::vector<TimeMs>> leg(n, std::vector<TimeMs>(n, kNoPath));
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      if (a == b) continue;
      leg[a][b] = travel(stops[a].place, stops[b].place).value_or(kNoPath);
    }
  }

  // best[mask][last]: shortest time to visit `mask` ending at `last` (service included).
  constexpr TimeMs kUnset = std::numeric_limits<TimeMs>::max();
  const std::size_t masks = std::size_t{1} << n;
  std::vector<TimeMs> best(masks * n, kUnset);
  std::vector<unsigned char> parent(masks * n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (required[k] == 0) best[(std::size_t{1} << k) * n + k] = stops[k].service;
  }
  for (std::size_t mask = 1; mask < masks; ++mask) {
    for (std::size_t last = 0; last < n; ++last) {
      const TimeMs here = best[mask * n + last];
      if (here == kUnset) continue;
      for (std::size_t next = 0; next < n; ++next) {
        if ((mask >> next) & 1u) continue;
        if ((required[next] & mask) != required[next] || leg[last][next] == kNoPath) continue;
        const std::size_t to = (mask | (std::size_t{1} << next)) * n + next;
        const TimeMs t = here + leg[last][next] + stops[next].service;
        if (t < best[to]) {
          best[to] = t;
          parent[to] = static_cast<unsigned char>(last);
        }
      }
    }
  }
  const std::size_t full = masks - 1;
  std::size_t last = n;
  for (std::size_t k = 0; k < n; ++k) {
    if (best[full * n + k] != kUnset && (last == n || best[full * n + k] < best[full * n + last])) last = k;
  }
  if (last == n)
    return std::string("no order of the stops picks up every object before its dropoff along existing paths");

  Block block;
  block.duration = best[full * n + last];
  std::size_t mask = full;
  for (std::size_t k = last;;) {
    block.order.push_back(k);
    const std::size_t previous = parent[mask * n + k];
    mask &= ~(std::size_t{1} << k);
    if (mask == 0) break;
    k = previous;
  }
  std::reverse(block.order.begin(), block.order.end());
  block.entry = stops[block.order.front()].place;
  block.exit = stops[block.order.back()].place;
  return block;
}

std::variant<Block, std::string> makeBlock(const TaskShape& shape, const ServiceTimes& times,
                                           const TravelFunction& travel) {
  const Location at = shape.destination;
  switch (shape.type) {
    case TaskType::GoToLocation: return Block{at, at, times.ask, {}};
    case TaskType::DeliverMessage: return Block{at, at, times.ask + times.speak, {}};
    case TaskType::Telepresence: {
      const TimeMs window = shape.window_end - shape.window_start;
      const TimeMs hold = times.telepresence_fills_window ? window : std::min(times.telepresence, window);
      return Block{at, at, std::max<TimeMs>(hold, 0), {}};
    }
    case TaskType::DeliverObject: {
      if (!shape.pickup) return std::string("a DeliverObject needs a pickup place");
      const auto leg = *shape.pickup == at ? std::optional<TimeMs>(0) : travel(*shape.pickup, at);
      if (!leg) return std::string("no path from the pickup place to the destination");
      return Block{*shape.pickup, at, 2 * times.ask + times.load + *leg + times.unload, {}};
    }
    case TaskType::MultiObjectDeliver: {
      std::vector<Stop> stops = shape.stops;
      for (Stop& stop : stops) {
        stop.service = times.ask + (stop.action == StopAction::Pickup ? times.load : times.unload);
      }
      return bestStopOrder(stops, travel);
    }
  }
  return std::string("unknown task type");
}

}  // namespace cobot::scheduling
