// cobot-server's DDS adapter: takes booking, cancel and query requests, robot status, task
// events and lost robots off the wire and feeds them, in the order they came, to the
// BookingService on one worker thread: the booking requests that are waiting together go in as
// one batch (one durable commit, then their replies), everything else one at a time. It writes
// the replies and publishes every schedule that changed.
#pragma once

#include "common/dds/options.h"
#include "common/time.h"
#include "server/booking/booking_service.h"

#include <atomic>
#include <memory>

namespace cobot::server {

class ServerNode {
 public:
  // `clock` is the fleet's clock (wall time, or the simulator's); it must outlive the node.
  ServerNode(const dds::DdsOptions& options, BookingService& service, const Clock& clock);
  ~ServerNode();

  // Runs until `stop` becomes true: requests are answered as they come, schedules published
  // when they change, the plan improved when requests are quiet.
  void run(const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::server
