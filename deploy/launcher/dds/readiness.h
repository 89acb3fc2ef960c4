// How the launcher sees over DDS that a process is ready: cobot-server answers a Ping query,
// the simulator publishes its clock, a robot publishes its RobotStatus.
#pragma once

#include "common/dds/options.h"
#include "common/time.h"
#include "deploy/launcher/plan.h"

#include <memory>
#include <string>
#include <vector>

namespace cobot::deploy {

class ReadinessProbes {
 public:
  // `steady_now` is the clock the caller's times are on (milliseconds).
  // `robots`: the robots whose status may be waited for.
  ReadinessProbes(const dds::DdsOptions& options, const std::vector<std::string>& robots, TimeMs (*steady_now)());
  ~ReadinessProbes();
  ReadinessProbes(const ReadinessProbes&) = delete;
  ReadinessProbes& operator=(const ReadinessProbes&) = delete;

  // Whether `spec` showed itself ready at or after `since`. Never blocks: pings go out from a
  // thread of their own while someone asks.
  bool ready(const ProcessSpec& spec, TimeMs since);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::deploy
