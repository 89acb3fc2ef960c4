// cobot-web's DDS adapter: one participant with the website's identity, a FleetClient of the
// server (FleetPort), and the readers that feed the LiveHub: every robot's status and schedule
// (robots as the server names them in its pings), the simulator's passers-by and its clock.
// Its threads tick the hub at `tick_hz` and ping the server every `ping_period`.
#pragma once

#include "common/dds/options.h"
#include "server/web/fleet_port.h"
#include "server/web/live.h"

#include <chrono>
#include <memory>

namespace cobot::web {

struct FleetLinkOptions {
  dds::DdsOptions dds;
  std::chrono::milliseconds timeout{5000};  // per request to the server
  double tick_hz = 10.0;                    // "poses" events per second at most
  std::chrono::milliseconds ping_period{1000};
};

class FleetLink final : public FleetPort {
 public:
  FleetLink(const FleetLinkOptions& options, LiveHub& hub);
  ~FleetLink() override;

  TimeMs now() const override;
  std::optional<BookingReply> book(const BookingRequest& request) override;
  std::optional<CancelReply> cancel(const CancelRequest& request) override;
  std::optional<QueryReply> query(const QueryRequest& request) override;
  std::optional<SessionReply> login(const std::string& user, const std::string& password) override;
  std::optional<SessionReply> logout(const std::string& token) override;
  std::optional<UserReply> manageUser(const UserRequest& request) override;
  std::optional<AuditReply> audit(const AuditRequest& request) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::web
