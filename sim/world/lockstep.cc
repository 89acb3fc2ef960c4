#include "sim/world/lockstep.h"

namespace cobot::sim {

std::vector<std::string> Lockstep::behind(const std::map<std::string, TimeMs>& ticks, TimeMs fleet_time) {
  std::vector<std::string> out;
  for (const auto& [robot, tick] : ticks) {
    if (auto it = let_go_.find(robot); it != let_go_.end()) {
      if (tick == it->second) continue;  // still silent
      let_go_.erase(it);                 // ticking again: followed again
    }
    if (tick + robot_tick_ <= fleet_time) out.push_back(robot);
  }
  return out;
}

void Lockstep::letGo(const std::vector<std::string>& robots, const std::map<std::string, TimeMs>& ticks) {
  for (const auto& robot : robots)
    if (auto it = ticks.find(robot); it != ticks.end()) let_go_[robot] = it->second;
}

}  // namespace cobot::sim
