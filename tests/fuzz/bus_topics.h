// The topics a real cobot-server and a real cobot-robot read, for fuzzing them over DDS: the
// request topics of every request kind (cobot/<kind>/request and cobot/<kind>/request/<robot>),
// each robot's status, event, schedule, dialog_in, scan, odometry and set_pose_request, and the
// fleet clock; each with the QoS profile its readers use, which process reads it, and a writer
// of seeded samples (wire_samples.h) for it. cobot-dds-fuzz writes them; bus_fuzz_test checks
// that each reading process refused samples on each of them.
#pragma once

#include "common/dds/node.h"
#include "tests/fuzz/wire_samples.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace cobot::fuzz {

// A writer on one topic; write() makes the next sample of the topic's type and sends it.
class BusWriter {
 public:
  virtual ~BusWriter() = default;
  virtual void write(SampleSource& source) = 0;
  virtual bool waitForReaders(std::chrono::milliseconds timeout) const = 0;
  std::uint64_t written = 0;      // accepted by the writer
  std::uint64_t not_written = 0;  // refused by the writer itself (resources, timeout)
  std::uint64_t unsendable = 0;   // the middleware threw serializing it (a string past its IDL bound)
};

struct BusTopic {
  std::string name;
  const char* qos = nullptr;
  bool server_reads = false;
  bool robot_reads = false;
  std::function<std::unique_ptr<BusWriter>(dds::Node&)> open;
};

// Every topic the server and the robots `robots` read; the fleet clock too with `clock`.
std::vector<BusTopic> busTopics(const std::vector<std::string>& robots, bool clock = true);

}  // namespace cobot::fuzz
