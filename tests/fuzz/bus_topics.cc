#include "tests/fuzz/bus_topics.h"

#include "common/dds/qos.h"
#include "common/dds/topics.h"

namespace cobot::fuzz {
namespace {

template <typename T>
class TypedWriter final : public BusWriter {
 public:
  using Make = T (SampleSource::*)();
  TypedWriter(dds::Node& node, const std::string& topic, const char* qos, Make make)
      : writer_(node.writer<T>(topic, qos)), make_(make) {}
  void write(SampleSource& source) override {
    const T sample = (source.*make_)();
    try {
      if (writer_->write(sample)) {
        ++written;
      } else {
        ++not_written;
      }
    } catch (const std::exception&) {
      ++unsendable;
    }
  }
  bool waitForReaders(std::chrono::milliseconds timeout) const override { return writer_->waitForReaders(1, timeout); }

 private:
  std::unique_ptr<dds::Writer<T>> writer_;
  Make make_;
};

// A topic's QoS profile and the samples it gets; the topic's name is given later.
struct Kind {
  const char* qos;
  std::function<std::unique_ptr<BusWriter>(dds::Node&, const std::string& topic)> open;
};

template <typename T>
Kind samplesOf(const char* qos, T (SampleSource::*make)()) {
  return {qos, [qos, make](dds::Node& node, const std::string& topic) {
            return std::make_unique<TypedWriter<T>>(node, topic, qos, make);
          }};
}

// The request kinds the server answers, each on cobot/<kind>/request and, for the kinds a robot
// sends (booking, cancel and query from its dialog), on every robot's cobot/<kind>/request/<robot>.
// A new kind is one line here (and its sample in wire_samples.h).
struct RequestKind {
  const char* name;
  bool per_robot;
  Kind kind;
};
const std::vector<RequestKind>& requestKinds() {
  static const std::vector<RequestKind> kinds{
      {dds::topics::kBooking, true, samplesOf(dds::qos::kRequest, &SampleSource::booking)},
      {dds::topics::kCancel, true, samplesOf(dds::qos::kRequest, &SampleSource::cancel)},
      {dds::topics::kQuery, true, samplesOf(dds::qos::kRequest, &SampleSource::query)},
      {dds::topics::kSession, false, samplesOf(dds::qos::kRequest, &SampleSource::session)},
      {dds::topics::kUsers, false, samplesOf(dds::qos::kRequest, &SampleSource::users)},
      {dds::topics::kAudit, false, samplesOf(dds::qos::kRequest, &SampleSource::audit)},
  };
  return kinds;
}

struct Leaf {
  const char* leaf;
  bool server_reads, robot_reads;
  Kind kind;
};

// The leaves of cobot/robot/<robot>/<leaf> that the server or the robot reads, with the QoS
// profile of those readers (server/dds/server_node.cc, robot/dds/robot_inputs.cc).
const std::vector<Leaf>& robotLeaves() {
  static const std::vector<Leaf> leaves{
      {dds::topics::kStatus, true, false, samplesOf(dds::qos::kStatus, &SampleSource::status)},
      {dds::topics::kTaskEvent, true, false, samplesOf(dds::qos::kEvents, &SampleSource::event)},
      {dds::topics::kSchedule, false, true, samplesOf(dds::qos::kSchedule, &SampleSource::schedule)},
      {dds::topics::kDialogInput, false, true, samplesOf(dds::qos::kRequest, &SampleSource::dialog)},
      {dds::topics::kLaserScan, false, true, samplesOf(dds::qos::kStream, &SampleSource::scan)},
      {dds::topics::kOdometry, false, true, samplesOf(dds::qos::kStream, &SampleSource::odometry)},
      {dds::topics::kSetPoseRequest, false, true, samplesOf(dds::qos::kRequest, &SampleSource::setPose)},
  };
  return leaves;
}

BusTopic named(std::string name, bool server_reads, bool robot_reads, const Kind& kind) {
  auto open = kind.open;
  return {name, kind.qos, server_reads, robot_reads, [open, name](dds::Node& node) { return open(node, name); }};
}

}  // namespace

std::vector<BusTopic> busTopics(const std::vector<std::string>& robots, bool clock) {
  std::vector<BusTopic> topics;
  for (const auto& request : requestKinds()) {
    topics.push_back(named(dds::topics::request(request.name), true, false, request.kind));
    if (request.per_robot)
      for (const auto& robot : robots)
        topics.push_back(named(dds::topics::robotRequest(request.name, robot), true, false, request.kind));
  }
  for (const auto& robot : robots)
    for (const auto& leaf : robotLeaves())
      topics.push_back(named(dds::topics::robot(robot, leaf.leaf), leaf.server_reads, leaf.robot_reads, leaf.kind));
  // Both follow the fleet clock when they run on the simulator's time (--sim-clock).
  if (clock)
    topics.push_back(named(dds::topics::kSimClock, true, true, samplesOf(dds::qos::kClock, &SampleSource::clock)));
  return topics;
}

}  // namespace cobot::fuzz
