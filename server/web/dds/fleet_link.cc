#include "server/web/dds/fleet_link.h"

#include "common/dds/clock_follower.h"
#include "common/dds/convert.h"
#include "common/dds/fleet_client.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "common/log.h"
#include "sim/dds/convert.h"

#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <shared_mutex>
#include <thread>

namespace cobot::web {

using namespace std::chrono_literals;

struct FleetLink::Impl {
  Impl(const FleetLinkOptions& o, LiveHub& h)
      : options(o), hub(h), node(o.dds, "cobot-web"), client(node, "cobot-web"), follower(node, sim_clock) {
    people =
        node.reader<msg::PasserbyState>(dds::topics::kPasserby, dds::qos::kStream, [this](const msg::PasserbyState& m) {
          const auto p = dds::fromWire<sim::PersonState>(m);
          hub.onPerson({p.id, p.pose, std::string(sim::toString(p.activity))});
        });
    people->onWriterLost([this](const msg::PasserbyState& m) { hub.onPersonGone(m.person_id().to_string()); });
    ticker = std::thread([this] { tickLoop(); });
    pinger = std::thread([this] { pingLoop(); });
  }
  ~Impl() {
    {
      std::lock_guard lock(stop_mutex);
      stopping = true;
    }
    stop_cv.notify_all();
    ticker.join();
    pinger.join();
  }

  TimeMs now() const { return sim_clock.started() ? sim_clock.now() : SystemClock().now(); }

  bool sleepFor(std::chrono::milliseconds d) {
    std::unique_lock lock(stop_mutex);
    return !stop_cv.wait_for(lock, d, [this] { return stopping; });
  }

  void tickLoop() {
    const auto period = std::chrono::microseconds(static_cast<long>(1e6 / std::max(0.5, options.tick_hz)));
    auto next = std::chrono::steady_clock::now();
    while (true) {
      next += period;
      {
        std::unique_lock lock(stop_mutex);
        if (stop_cv.wait_until(lock, next, [this] { return stopping; })) return;
      }
      hub.tick(now());
    }
  }

  void pingLoop() {
    while (true) {
      std::optional<QueryReply> pong;
      {
        std::shared_lock lock(client_mutex);
        pong = client.query({.kind = QueryKind::Ping}, std::max(options.ping_period, 500ms));
      }
      if (pong) follow(pong->robots);
      hub.onServer(pong.has_value(), pong ? pong->robots : std::vector<std::string>{}, now());
      if (!sleepFor(options.ping_period)) return;
    }
  }

  // Readers for robots the server named that we do not follow yet.
  void follow(const std::vector<std::string>& robots) {
    std::lock_guard lock(readers_mutex);
    for (const auto& id : robots) {
      if (!dds::topics::validTopicPart(id) || followed.count(id)) continue;
      followed.insert(id);
      log::info("following robot {} (the server names it)", id);
      auto status = node.reader<msg::RobotStatus>(dds::topics::robot(id, dds::topics::kStatus), dds::qos::kStatus,
                                                  [this, id](const msg::RobotStatus& m) {
                                                    auto s = dds::fromWire<RobotStatus>(m);
                                                    if (s.robot != id) return;  // only what its own topic may carry
                                                    if (std::lock_guard lock(heard_mutex); heard.insert(id).second)
                                                      log::info("first status from robot {}", id);
                                                    hub.onStatus(s);
                                                  });
      status->onWriterLost([this, id](const msg::RobotStatus&) {
        log::info("robot {} stopped reporting (its status writer went away or lost liveliness)", id);
        hub.onStatusLost(id);
      });
      statuses.push_back(std::move(status));
      schedules.push_back(node.reader<msg::RobotSchedule>(dds::topics::robot(id, dds::topics::kSchedule),
                                                          dds::qos::kSchedule, [this, id](const msg::RobotSchedule& m) {
                                                            auto s = dds::fromWire<RobotSchedule>(m);
                                                            if (s.robot == id) hub.onSchedule(s);
                                                          }));
    }
  }

  FleetLinkOptions options;
  LiveHub& hub;
  dds::Node node;
  // FleetClient keeps the token of its last sign-in for requests that carry none; the website
  // gives every request its session's token, and signs in for many people: sign-ins and
  // sign-outs take this exclusively (and forget the token again), everything else shared.
  std::shared_mutex client_mutex;
  dds::FleetClient client;
  SimClock sim_clock;
  dds::ClockFollower follower;
  std::unique_ptr<dds::Reader<msg::PasserbyState>> people;
  std::mutex readers_mutex;
  std::mutex heard_mutex;
  std::set<std::string> heard;  // robots whose status came
  std::set<std::string> followed;
  std::vector<std::unique_ptr<dds::Reader<msg::RobotStatus>>> statuses;
  std::vector<std::unique_ptr<dds::Reader<msg::RobotSchedule>>> schedules;
  std::mutex stop_mutex;
  std::condition_variable stop_cv;
  bool stopping = false;
  std::thread ticker, pinger;
};

FleetLink::FleetLink(const FleetLinkOptions& options, LiveHub& hub) : impl_(std::make_unique<Impl>(options, hub)) {}
FleetLink::~FleetLink() = default;

TimeMs FleetLink::now() const { return impl_->now(); }

std::optional<BookingReply> FleetLink::book(const BookingRequest& request) {
  std::shared_lock lock(impl_->client_mutex);
  return impl_->client.book(request, impl_->options.timeout);
}

std::optional<CancelReply> FleetLink::cancel(const CancelRequest& request) {
  std::shared_lock lock(impl_->client_mutex);
  return impl_->client.cancel(request, impl_->options.timeout);
}

std::optional<QueryReply> FleetLink::query(const QueryRequest& request) {
  std::shared_lock lock(impl_->client_mutex);
  return impl_->client.query(request, impl_->options.timeout);
}

std::optional<SessionReply> FleetLink::login(const std::string& user, const std::string& password) {
  std::unique_lock lock(impl_->client_mutex);
  auto reply = impl_->client.login(user, password, impl_->options.timeout);
  impl_->client.useToken("");
  return reply;
}

std::optional<SessionReply> FleetLink::logout(const std::string& token) {
  if (token.empty()) return std::nullopt;
  std::unique_lock lock(impl_->client_mutex);
  return impl_->client.logout(impl_->options.timeout, token);
}

std::optional<UserReply> FleetLink::manageUser(const UserRequest& request) {
  std::shared_lock lock(impl_->client_mutex);
  return impl_->client.manageUser(request, impl_->options.timeout);
}

std::optional<AuditReply> FleetLink::audit(const AuditRequest& request) {
  std::shared_lock lock(impl_->client_mutex);
  return impl_->client.audit(request, impl_->options.timeout);
}

}  // namespace cobot::web
