// Which robots' schedules to send, and under which revision: a robot is sent its schedule when it
// would act differently on it than on the one it was sent last (other tasks, another order,
// another field, or a planned time moved by the tolerance or more), with a revision above every
// one it was sent before, in this server lifetime and in any earlier one.
//
// Single-threaded, no middleware, no clock: every call takes `now` (fleet time).
#pragma once

#include "common/fleet.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace cobot::server {

// Whether two planned times differ by `tolerance` or more (at least by 1 ms).
bool plannedTimeMoved(TimeMs a, TimeMs b, TimeMs tolerance);

class SchedulePublisher {
 public:
  explicit SchedulePublisher(TimeMs tolerance) : tolerance_(tolerance) {}

  // A new server lifetime: its revisions start at `now` (above anything an earlier one could
  // have sent, whose revisions started at its own start) and nothing counts as sent, so every
  // robot gets its schedule, even an empty one.
  void restart(TimeMs now);
  // `robot` is sent its schedule next time whatever it holds (it joined or came back and may
  // have lost what it was sent).
  void resend(const std::string& robot) { sent_.erase(robot); }

  // The schedules of `robots` that changed since they were last sent, each with its new
  // revision; `schedules` holds each robot's tasks in execution order (absent: none).
  std::vector<RobotSchedule> takeChanged(const std::vector<std::string>& robots,
                                         const std::map<std::string, std::vector<Task>>& schedules, TimeMs now);

  // The revision `robot` was last sent (0: none yet).
  std::int64_t revision(const std::string& robot) const;

 private:
  bool moved(const std::vector<Task>& sent, const std::vector<Task>& next) const;

  TimeMs tolerance_;
  std::map<std::string, std::vector<Task>> sent_;
  std::map<std::string, std::int64_t> revisions_;
  std::int64_t revision_base_ = 0;
};

}  // namespace cobot::server
