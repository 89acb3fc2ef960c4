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
  FleetClient(Node& node, const std::string& client_prefix);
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
