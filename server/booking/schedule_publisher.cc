#include "server/booking/schedule_publisher.h"

#include <algorithm>

namespace cobot::server {

bool plannedTimeMoved(TimeMs a, TimeMs b, TimeMs tolerance) {
  return (a > b ? a - b : b - a) >= std::max<TimeMs>(tolerance, 1);
}

void SchedulePublisher::restart(TimeMs now) {
  revision_base_ = now;
  sent_.clear();
}

bool SchedulePublisher::moved(const std::vector<Task>& sent, const std::vector<Task>& next) const {
  if (sent.size() != next.size()) return true;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    Task a = sent[i];
    const Task& b = next[i];
    if (!plannedTimeMoved(a.planned_start, b.planned_start, tolerance_)) a.planned_start = b.planned_start;
    if (!plannedTimeMoved(a.planned_end, b.planned_end, tolerance_)) a.planned_end = b.planned_end;
    if (!(a == b)) return true;
  }
  return false;
}

std::vector<RobotSchedule> SchedulePublisher::takeChanged(const std::vector<std::string>& robots,
                                                          const std::map<std::string, std::vector<Task>>& schedules,
                                                          TimeMs now) {
  static const std::vector<Task> kNone;
  std::vector<RobotSchedule> changed;
  for (const auto& id : robots) {
    const auto found = schedules.find(id);
    const auto& list = found == schedules.end() ? kNone : found->second;
    const auto sent = sent_.find(id);
    if (sent != sent_.end() && !moved(sent->second, list)) continue;
    sent_[id] = list;
    const std::int64_t revision = std::max(revisions_[id] + 1, revision_base_);
    revisions_[id] = revision;
    changed.push_back({id, revision, now, list});
  }
  return changed;
}

std::int64_t SchedulePublisher::revision(const std::string& robot) const {
  const auto it = revisions_.find(robot);
  return it == revisions_.end() ? 0 : it->second;
}

}  // namespace cobot::server
