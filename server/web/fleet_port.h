// What the website needs from the fleet, as the seam between its HTTP adapter and its DDS
// adapter (server/web/dds/fleet_link.h): the server's request/reply exchanges in core types,
// each waiting at most the link's timeout (nullopt: no answer), and the fleet's time.
#pragma once

#include "common/accounts.h"
#include "common/booking.h"
#include "common/time.h"

#include <optional>
#include <string>

namespace cobot::web {

class FleetPort {
 public:
  virtual ~FleetPort() = default;
  // The fleet's clock: the simulator's when one publishes it, else wall time.
  virtual TimeMs now() const = 0;
  virtual std::optional<BookingReply> book(const BookingRequest& request) = 0;
  virtual std::optional<CancelReply> cancel(const CancelRequest& request) = 0;
  virtual std::optional<QueryReply> query(const QueryRequest& request) = 0;
  virtual std::optional<SessionReply> login(const std::string& user, const std::string& password) = 0;
  virtual std::optional<SessionReply> logout(const std::string& token) = 0;
  virtual std::optional<UserReply> manageUser(const UserRequest& request) = 0;
  virtual std::optional<AuditReply> audit(const AuditRequest& request) = 0;
};

}  // namespace cobot::web
