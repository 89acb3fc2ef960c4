// cobot-server's DDS adapter: takes booking, cancel and query requests, sign-in, user and audit
// requests, robot status, task events and lost robots off the wire and feeds them, in the order
// they came, to the cores on one worker thread: client requests through the RequestGate (which
// checks their tokens), the rest to the BookingService. The booking requests that are waiting
// together go in as one batch (one durable commit, then their replies), everything else one at
// a time. It stamps each request with where it came from (identity, via_robot: never read from
// the wire), writes the replies and publishes every schedule that changed.
#pragma once

#include "common/dds/options.h"
#include "common/time.h"
#include "server/accounts/request_gate.h"

#include <atomic>
#include <memory>

namespace cobot::server {

class ServerNode {
 public:
  // `clock` is the fleet's clock (wall time, or the simulator's); it and `gate` must outlive the node.
  ServerNode(const dds::DdsOptions& options, accounts::RequestGate& gate, const Clock& clock);
  ~ServerNode();

  // Runs until `stop` becomes true: requests are answered as they come, schedules published
  // when they change, the plan improved when requests are quiet.
  void run(const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::server
