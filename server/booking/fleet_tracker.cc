#include "server/booking/fleet_tracker.h"

#include "common/log.h"

namespace cobot::server {

FleetTracker::FleetTracker(std::vector<RobotState> robots, TimeMs lost_grace) : lost_grace_(lost_grace) {
  for (auto& r : robots) robots_[r.id] = std::move(r);
}

FleetTracker::Arrival FleetTracker::onStatus(const RobotStatus& status, TimeMs now) {
  if (status.robot.empty()) return Arrival::Known;
  auto [it, added] = robots_.try_emplace(status.robot, RobotState{.id = status.robot});
  RobotState& r = it->second;
  const bool revived = !r.alive;
  if (r.silent_since) log::info("robot {} is back within its grace period; it keeps its tasks", status.robot);
  r.silent_since.reset();
  r.pose = status.pose;
  r.alive = true;
  r.seen = true;
  r.current_task = status.current_task;
  r.carrying = status.objects_carried;
  r.last_status = now;
  r.eta = status.eta;
  if (added) {
    log::info("robot {} joined the fleet", status.robot);
    return Arrival::Joined;
  }
  if (revived) {
    log::info("robot {} is back", status.robot);
    return Arrival::Returned;
  }
  return Arrival::Known;
}

void FleetTracker::onLost(const std::string& robot, TimeMs now) {
  auto it = robots_.find(robot);
  if (it == robots_.end() || !it->second.alive || it->second.silent_since) return;
  it->second.silent_since = now;
  log::warn("robot {} went silent (liveliness lost): its tasks move to others unless it is back within {} s", robot,
            lost_grace_ / kSecondMs);
}

std::vector<std::string> FleetTracker::takeGivenUp(TimeMs now) {
  if (!started_at_) started_at_ = now;
  std::vector<std::string> gone;
  for (auto& [id, r] : robots_) {
    if (r.silent_since && now - *r.silent_since >= lost_grace_) {
      gone.push_back(id);
    } else if (!r.seen && r.alive && now - *started_at_ >= lost_grace_) {
      // Configured but never heard from: not a robot to plan on until its first status.
      log::warn("robot {} has not reported in the {} s since the start", id, lost_grace_ / kSecondMs);
      gone.push_back(id);
    } else {
      continue;
    }
    r.silent_since.reset();
    r.alive = false;
  }
  return gone;
}

const RobotState* FleetTracker::find(const std::string& id) const {
  auto it = robots_.find(id);
  return it == robots_.end() ? nullptr : &it->second;
}

std::vector<RobotState> FleetTracker::list() const {
  std::vector<RobotState> out;
  for (const auto& [id, r] : robots_) out.push_back(r);
  return out;
}

}  // namespace cobot::server
