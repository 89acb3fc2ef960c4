#include "robot/core/robot_runner.h"

#include "common/log.h"
#include "robot/core/self_measurement.h"

#include <algorithm>
#include <thread>

namespace cobot::robot {

RobotRunner::RobotRunner(std::vector<RunnableRobot*> robots, const Clock& clock, RunnerOptions options)
    : robots_(std::move(robots)), clock_(clock), options_(options) {}

void RobotRunner::run(const std::atomic<bool>& stop) {
  constexpr std::chrono::milliseconds kWakeUp{100};  // wall time between looks at `stop`
  std::thread dialogs([&] {
    while (!stop) {
      const TimeMs now = clock_.now();
      for (auto* r : robots_) r->dialogStep(now);
      clock_.waitUntil(now + options_.dialog_period, kWakeUp);
    }
  });
  std::int64_t ticks = 0, late_ticks = 0;
  TimeMs tick_late_max = 0;
  TimeMs next = clock_.now();
  TimeMs next_stats = next + options_.stats_every;
  while (!stop) {
    if (!clock_.waitUntil(next, kWakeUp)) continue;
    const TimeMs now = clock_.now();
    ++ticks;
    if (now - next >= options_.control_period) ++late_ticks;
    tick_late_max = std::max(tick_late_max, now - next);
    for (auto* r : robots_) r->step(now);
    if (options_.stats_every > 0 && now >= next_stats) {
      for (auto* r : robots_) {
        const ScanStats s = r->takeScanStats();
        const SelfMeasurement m{r->id(), now,       ticks,     late_ticks, tick_late_max, s.scans,
                                s.late,  s.dropped, s.age_max, s.cpu_ms,   s.cpu_max_ms};
        log::info("{}", m.format());
      }
      tick_late_max = 0;
      next_stats = now + options_.stats_every;
    }
    next = now + options_.control_period;
  }
  dialogs.join();
  for (auto* r : robots_) r->halt(clock_.now());
}

}  // namespace cobot::robot
