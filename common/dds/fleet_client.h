// A client of cobot-server over DDS, in core types: book, cancel and query, sign in and out,
// manage users and read the audit log, each a request/reply with a timeout. Used by cobotctl,
// by the robots' dialog (the paper's TrySchedule and AbortTask), the simulator's scenario and
// by tests. After useToken() (or a successful login()) every request that carries a token and
// has none gets the client's.
#pragma once

#include "common/accounts.h"
#include "common/booking.h"
#include "common/dds/node.h"

#include <chrono>
#include <memory>
#include <optional>
#include <string>

namespace cobot::dds {

class FleetClient {
 public:
  // A person's or a process's client: requests on the shared request topics, replies on the
  // node's identity's reply topics. With `robot`: robot `robot`'s own client (its dialog), on
  // that robot's request and reply topics, which only it may use on a secure bus.
  FleetClient(Node& node, const std::string& client_prefix, const std::string& robot = "");
  ~FleetClient();

  const std::string& clientId() const;
  // True once the server's booking, cancel, query and session endpoints all matched.
  bool waitForServer(std::chrono::milliseconds timeout) const;

  // nullopt: no reply within the timeout (no server, or it is down).
  std::optional<BookingReply> book(BookingRequest request, std::chrono::milliseconds timeout);
  std::optional<CancelReply> cancel(CancelRequest request, std::chrono::milliseconds timeout);
  std::optional<QueryReply> query(QueryRequest request, std::chrono::milliseconds timeout);

  // Signs in; on success the client uses the new token from then on.
  std::optional<SessionReply> login(const std::string& user, const std::string& password,
                                    std::chrono::milliseconds timeout);
  // Revokes the client's token (or `token`, when given).
  std::optional<SessionReply> logout(std::chrono::milliseconds timeout, const std::string& token = {});
  std::optional<UserReply> manageUser(UserRequest request, std::chrono::milliseconds timeout);
  std::optional<AuditReply> audit(AuditRequest request, std::chrono::milliseconds timeout);

  void useToken(std::string token);
  const std::string& token() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::dds
