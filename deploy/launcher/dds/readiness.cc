#include "deploy/launcher/dds/readiness.h"

#include "common/dds/fleet_client.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"

#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>

namespace cobot::deploy {

using namespace std::chrono_literals;

struct ReadinessProbes::Impl {
  Impl(const dds::DdsOptions& options, const std::vector<std::string>& robots, TimeMs (*steady_now)())
      : now(steady_now),
        node(options, "cobot-launch"),
        client(node, "cobot-launch"),
        clock(node.reader<msg::SimClock>(dds::topics::kSimClock, dds::qos::kClock,
                                         [this](const msg::SimClock&) {
                                           std::lock_guard lock(mutex);
                                           clock_seen = now();
                                         })),
        pinger([this] { pingWhileAsked(); }) {
    for (const auto& id : robots) {
      statuses.push_back(node.reader<msg::RobotStatus>(dds::topics::robot(id, dds::topics::kStatus), dds::qos::kStatus,
                                                       [this, id](const msg::RobotStatus& s) {
                                                         if (s.robot_id() != id) return;
                                                         std::lock_guard lock(mutex);
                                                         robot_seen[id] = now();
                                                       }));
    }
  }

  ~Impl() {
    {
      std::lock_guard lock(mutex);
      stop = true;
    }
    wake.notify_all();
    pinger.join();
  }

  // Pings only while someone waits for a server, so a running fleet is not pinged forever.
  void pingWhileAsked() {
    std::unique_lock lock(mutex);
    while (!stop) {
      wake.wait(lock, [&] { return stop || ping_wanted; });
      if (stop) break;
      ping_wanted = false;
      lock.unlock();
      std::optional<QueryReply> pong;
      if (client.waitForServer(500ms)) pong = client.query({.kind = QueryKind::Ping}, 1000ms);
      lock.lock();
      if (pong)
        pong_seen = now();
      else
        wake.wait_for(lock, 200ms, [&] { return stop; });
    }
  }

  TimeMs (*now)();
  dds::Node node;
  dds::FleetClient client;
  std::mutex mutex;
  std::condition_variable wake;
  bool stop = false;
  bool ping_wanted = false;
  TimeMs pong_seen = -1;
  TimeMs clock_seen = -1;
  std::map<std::string, TimeMs> robot_seen;
  std::unique_ptr<dds::Reader<msg::SimClock>> clock;
  std::thread pinger;
  std::vector<std::unique_ptr<dds::Reader<msg::RobotStatus>>> statuses;
};

ReadinessProbes::ReadinessProbes(const dds::DdsOptions& options, const std::vector<std::string>& robots,
                                 TimeMs (*steady_now)())
    : impl_(std::make_unique<Impl>(options, robots, steady_now)) {}

ReadinessProbes::~ReadinessProbes() = default;

bool ReadinessProbes::ready(const ProcessSpec& spec, TimeMs since) {
  std::lock_guard lock(impl_->mutex);
  switch (spec.readiness) {
    case Readiness::Started: return true;
    case Readiness::ServerPing:
      if (impl_->pong_seen >= since) return true;
      impl_->ping_wanted = true;
      impl_->wake.notify_all();
      return false;
    case Readiness::SimClock: return impl_->clock_seen >= since;
    case Readiness::RobotStatus: {
      auto it = impl_->robot_seen.find(spec.robot_id);
      return it != impl_->robot_seen.end() && it->second >= since;
    }
  }
  return false;
}

}  // namespace cobot::deploy
