// A client of cobot-server over DDS, in core types: book, cancel and query, each a
// request/reply with a timeout. Used by cobotctl, by the robots' dialog (the paper's
// TrySchedule and AbortTask) and by tests.
#pragma once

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
  // True once the server's request readers and reply writers all matched.
  bool waitForServer(std::chrono::milliseconds timeout) const;

  // nullopt: no reply within the timeout (no server, or it is down).
  std::optional<BookingReply> book(BookingRequest request, std::chrono::milliseconds timeout);
  std::optional<CancelReply> cancel(CancelRequest request, std::chrono::milliseconds timeout);
  std::optional<QueryReply> query(QueryRequest request, std::chrono::milliseconds timeout);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::dds
