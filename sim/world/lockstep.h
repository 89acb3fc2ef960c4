// How far the simulated world may run ahead of the robots' control loops. Each robot process
// steps on the fleet clock and sends a velocity command at every control tick, stamped with the
// tick's fleet time; the clock does not move past a time until every robot that follows it has
// ticked within one control period of it. So a run does the same whatever the machine's load:
// a slow robot slows the clock, it does not miss ticks. A robot that does not tick within
// `patience` of wall time (killed, hung) is let go, logged by the caller, and followed again
// from its next tick on. Pure: the caller measures the wall time.
#pragma once

#include "common/time.h"

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace cobot::sim {

class Lockstep {
 public:
  // `robot_tick`: the robots' control period in fleet ms (cobot-robot: 50).
  explicit Lockstep(TimeMs robot_tick) : robot_tick_(robot_tick) {}

  // The robots (of `ticks`: robot -> fleet time of its newest tick, for robots that are up) the
  // clock must wait for before it moves past `fleet_time`.
  std::vector<std::string> behind(const std::map<std::string, TimeMs>& ticks, TimeMs fleet_time);
  // Lets `robots` go (they did not tick within the patience) until their tick moves on.
  void letGo(const std::vector<std::string>& robots, const std::map<std::string, TimeMs>& ticks);

 private:
  TimeMs robot_tick_;
  std::map<std::string, TimeMs> let_go_;  // robot -> the tick it was let go at
};

}  // namespace cobot::sim
