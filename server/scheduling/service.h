// Service times per task type and action, and the reduction of a task description (type,
// places, stops) to the block the scheduler plans: entry place, exit place, duration
// (everything inside the block, including its own internal travel) and, for a
// MultiObjectDeliver, the best feasible order of its stops.
#pragma once

#include "common/task.h"
#include "common/time.h"
#include "server/scheduling/problem.h"

#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace cobot::scheduling {

// What each action takes at a place. Defaults are the values the CoBots' dialogs need.
struct ServiceTimes {
  TimeMs ask = 20 * kSecondMs;     // ask a person for help or confirm an arrival, per visit
  TimeMs load = 30 * kSecondMs;    // an object is put into the basket
  TimeMs unload = 30 * kSecondMs;  // an object is taken out
  TimeMs speak = 15 * kSecondMs;   // say a message
  // Telepresence holds the robot until its window ends (the block fills the window), or, with
  // `telepresence_fills_window` false, for `telepresence` (or the window, if shorter).
  bool telepresence_fills_window = true;
  TimeMs telepresence = 15 * kMinuteMs;

  // Throws std::invalid_argument on a negative time.
  void validate() const;
};

// Travel time between two places of the map (nullopt: no path); e.g. TravelOracle's
// placeTravelTime.
using TravelFunction = std::function<std::optional<TimeMs>(Location, Location)>;

struct Stop {
  Location place = 0;
  StopAction action = StopAction::Dropoff;
  std::string object;  // a dropoff whose object has no pickup here is already carried
  TimeMs service = 0;  // time spent at this stop
};

struct Block {
  Location entry = 0;
  Location exit = 0;
  TimeMs duration = 0;
  std::vector<std::size_t> order;  // stop indices in visiting order (MultiObjectDeliver)
};

// The visiting order of `stops` with the shortest total time (service plus travel between
// them) in which every object is picked up before it is dropped off. Exact (dynamic
// programming over subsets): at most kMaxStops stops. A string says why none exists.
inline constexpr std::size_t kMaxStops = 14;
std::variant<Block, std::string> bestStopOrder(const std::vector<Stop>& stops, const TravelFunction& travel);

// A task description in place indices.
struct TaskShape {
  TaskType type = TaskType::GoToLocation;
  Location destination = 0;        // all but MultiObjectDeliver
  std::optional<Location> pickup;  // DeliverObject: where the object is loaded
  // MultiObjectDeliver: service is filled in from ServiceTimes (ask + load / ask + unload).
  std::vector<Stop> stops;
  TimeMs window_start = 0;
  TimeMs window_end = 0;
};

// The block of a task: GoToLocation (ask: confirm arrival), DeliverObject (ask + load at the
// pickup, travel, ask + unload at the destination), DeliverMessage (ask + speak),
// Telepresence (see ServiceTimes), MultiObjectDeliver (bestStopOrder). A string says why
// it cannot be built (a missing pickup, no path, no feasible stop order).
std::variant<Block, std::string> makeBlock(const TaskShape& shape, const ServiceTimes& times,
                                           const TravelFunction& travel);

}  // namespace cobot::scheduling
