#include "server/dds/server_node.h"

#include "common/dds/convert.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "common/log.h"

#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <variant>

namespace cobot::server {

namespace {
// The most booking requests one commit covers: a long queue is answered in several commits
// rather than all at the end of one.
constexpr std::size_t kMaxBookingBatch = 64;

struct RobotLost {
  std::string robot;
};
using Work = std::variant<BookingRequest, CancelRequest, QueryRequest, SessionRequest, UserRequest, AuditRequest,
                          RobotStatus, TaskEvent, RobotLost>;

// The client id of a robot's dialog: the robot process's FleetClient ("cobot-robot-<id>-...").
constexpr std::string_view kRobotClientPrefix = "cobot-robot-";

// Where a request came from, from the channel it arrived on, never from its content: `identity`
// who sent it, `via_robot` the robot whose dialog made it.
template <typename Request>
Request stamped(Request request) {
  request.identity = request.client_id;  // TODO(bus): the sender's DDS Security identity
  // TODO(bus): the robot whose per-robot request topic this came in on; until then a robot
  // process is known by its client id, which anyone on the bus can claim.
  if (request.client_id.starts_with(kRobotClientPrefix)) {
    std::string robot;
    if constexpr (requires { request.robot; }) robot = request.robot;
    request.via_robot = robot.empty() ? request.client_id : robot;
  }
  return request;
}
}  // namespace

struct ServerNode::Impl {
  Impl(const dds::DdsOptions& options, RequestGate& gate, const Clock& clock)
      : gate(gate), service(gate.booking()), clock(clock), node(options, "cobot-server") {
    using namespace dds;
    booking_replies = node.writer<msg::BookingReply>(topics::kBookingReply, qos::kRequest);
    cancel_replies = node.writer<msg::CancelReply>(topics::kCancelReply, qos::kRequest);
    query_replies = node.writer<msg::QueryReply>(topics::kQueryReply, qos::kRequest);
    session_replies = node.writer<msg::SessionReply>(topics::kSessionReply, qos::kRequest);
    user_replies = node.writer<msg::UserReply>(topics::kUsersReply, qos::kRequest);
    audit_replies = node.writer<msg::AuditReply>(topics::kAuditReply, qos::kRequest);
    schedules = node.writer<msg::RobotSchedule>(topics::kRobotSchedule, qos::kSchedule);
    booking_requests = node.reader<msg::BookingRequest>(topics::kBookingRequest, qos::kRequest,
        [this](const msg::BookingRequest& w) { push(stamped(fromWire<BookingRequest>(w))); });
    cancel_requests = node.reader<msg::CancelRequest>(topics::kCancelRequest, qos::kRequest,
        [this](const msg::CancelRequest& w) { push(stamped(fromWire<CancelRequest>(w))); });
    query_requests = node.reader<msg::QueryRequest>(topics::kQueryRequest, qos::kRequest,
        [this](const msg::QueryRequest& w) { push(stamped(fromWire<QueryRequest>(w))); });
    session_requests = node.reader<msg::SessionRequest>(topics::kSessionRequest, qos::kRequest,
        [this](const msg::SessionRequest& w) { push(stamped(fromWire<SessionRequest>(w))); });
    user_requests = node.reader<msg::UserRequest>(topics::kUsersRequest, qos::kRequest,
        [this](const msg::UserRequest& w) { push(stamped(fromWire<UserRequest>(w))); });
    audit_requests = node.reader<msg::AuditRequest>(topics::kAuditRequest, qos::kRequest,
        [this](const msg::AuditRequest& w) { push(stamped(fromWire<AuditRequest>(w))); });
    statuses = node.reader<msg::RobotStatus>(topics::kRobotStatus, qos::kStatus,
        [this](const msg::RobotStatus& w) { push(fromWire<RobotStatus>(w)); });
    statuses->onWriterLost([this](const msg::RobotStatus& last) {
      push(RobotLost{fromWire<RobotStatus>(last).robot});
    });
    events = node.reader<msg::TaskEvent>(topics::kTaskEvent, qos::kRequest,
        [this](const msg::TaskEvent& w) { push(fromWire<TaskEvent>(w)); });
  }

  void push(Work work) {
    {
      std::lock_guard lock(mutex);
      queue.push_back(std::move(work));
    }
    interrupt = true;  // an improvement in progress yields to the request
    ready.notify_one();
  }

  void handle(const Work& work) {
    const TimeMs now = clock.now();
    std::visit(
        [&](const auto& item) {
          using T = std::decay_t<decltype(item)>;
          // Every request gets exactly one reply, also when the core fails (a broken database).
          if constexpr (std::is_same_v<T, BookingRequest>) {
            // Answered with the other bookings waiting with it, after their commit.
            bookings.push_back(item);
            if (bookings.size() >= kMaxBookingBatch) flushBookings();
          } else if constexpr (std::is_same_v<T, CancelRequest>) {
            respond<CancelReply, msg::CancelReply>(item, *cancel_replies, [&] { return gate.cancel(item, now); });
          } else if constexpr (std::is_same_v<T, QueryRequest>) {
            QueryReply reply{.client_id = item.client_id, .request_id = item.request_id};
            answer(reply, [&] { reply = gate.query(item, now); });
            dds::convert(reply, query_wire);
            query_replies->write(query_wire);
          } else if constexpr (std::is_same_v<T, SessionRequest>) {
            respond<SessionReply, msg::SessionReply>(item, *session_replies, [&] { return gate.session(item, now); });
          } else if constexpr (std::is_same_v<T, UserRequest>) {
            respond<UserReply, msg::UserReply>(item, *user_replies, [&] { return gate.manageUser(item, now); });
          } else if constexpr (std::is_same_v<T, AuditRequest>) {
            respond<AuditReply, msg::AuditReply>(item, *audit_replies, [&] { return gate.audit(item, now); });
          } else if constexpr (std::is_same_v<T, RobotStatus>) {
            service.onStatus(item, now);
          } else if constexpr (std::is_same_v<T, TaskEvent>) {
            service.onEvent(item, now);
          } else {
            service.onRobotLost(item.robot, now);
          }
        },
        work);
  }

  // Books the waiting booking requests as one batch and writes their replies, which the core
  // hands out only after the batch's commit.
  void flushBookings() {
    if (bookings.empty()) return;
    std::vector<BookingReply> replies;
    try {
      replies = gate.bookBatch(bookings, clock.now());
    } catch (const std::exception& e) {
      log::error("a batch of {} bookings failed: {}", bookings.size(), e.what());
    }
    for (std::size_t i = 0; i < bookings.size(); ++i) {
      BookingReply reply;
      if (i < replies.size()) {
        reply = std::move(replies[i]);
      } else {
        reply = {.client_id = bookings[i].client_id, .request_id = bookings[i].request_id};
        reply.status = ReplyStatus::Error;
        reply.reason = "server error: the booking could not be processed";
      }
      dds::convert(reply, booking_wire);
      booking_replies->write(booking_wire);
    }
    bookings.clear();
  }

  // Everything drained from the queue, in order: consecutive booking requests become one
  // batch; any other item first flushes the bookings before it, so each item sees the state
  // the items before it left.
  void handleAll(const std::deque<Work>& batch) {
    for (const auto& work : batch) {
      if (!std::holds_alternative<BookingRequest>(work)) flushBookings();
      try {
        handle(work);
      } catch (const std::exception& e) {
        // A broken database or an internal error must not take the server down silently.
        log::error("request failed: {}", e.what());
      }
    }
    flushBookings();
  }

  // The core's reply to `request` (an Error reply when the core fails), written.
  template <typename Reply, typename Wire, typename Request, typename Body>
  static void respond(const Request& request, dds::Writer<Wire>& writer, Body&& body) {
    Reply reply;
    reply.client_id = request.client_id;
    reply.request_id = request.request_id;
    answer(reply, [&] { reply = body(); });
    writer.write(dds::toWire<Wire>(reply));
  }

  template <typename Reply, typename Body>
  static void answer(Reply& reply, Body&& body) {
    try {
      body();
    } catch (const std::exception& e) {
      log::error("request {} of {} failed: {}", reply.request_id, reply.client_id, e.what());
      reply.status = ReplyStatus::Error;
      reply.reason = std::string("server error: ") + e.what();
    }
  }

  void publishChanged() {
    for (const auto& schedule : service.takeChangedSchedules(clock.now())) {
      auto& wire = schedule_wire[schedule.robot];
      dds::convert(schedule, wire);
      if (!schedules->write(wire))
        log::error("could not publish the schedule of {}", schedule.robot);
      else
        log::info("schedule of {} -> revision {} ({} tasks)", schedule.robot, schedule.revision, schedule.tasks.size());
    }
  }

  RequestGate& gate;
  BookingService& service;
  const Clock& clock;
  dds::Node node;
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<Work> queue;
  std::vector<BookingRequest> bookings;  // taken from the queue, not yet booked (worker only)
  // Wire samples refilled for every write (worker only): constructing a generated type
  // registers every TypeObject of its IDL files again (fastddsgen 2.3 with -typeobject), tens
  // of microseconds each -- per reply, and per task of every schedule published.
  msg::BookingReply booking_wire;
  msg::QueryReply query_wire;
  std::map<std::string, msg::RobotSchedule> schedule_wire;
  std::atomic<bool> interrupt{false};
  std::unique_ptr<dds::Writer<msg::BookingReply>> booking_replies;
  std::unique_ptr<dds::Writer<msg::CancelReply>> cancel_replies;
  std::unique_ptr<dds::Writer<msg::QueryReply>> query_replies;
  std::unique_ptr<dds::Writer<msg::SessionReply>> session_replies;
  std::unique_ptr<dds::Writer<msg::UserReply>> user_replies;
  std::unique_ptr<dds::Writer<msg::AuditReply>> audit_replies;
  std::unique_ptr<dds::Writer<msg::RobotSchedule>> schedules;
  std::unique_ptr<dds::Reader<msg::BookingRequest>> booking_requests;
  std::unique_ptr<dds::Reader<msg::CancelRequest>> cancel_requests;
  std::unique_ptr<dds::Reader<msg::QueryRequest>> query_requests;
  std::unique_ptr<dds::Reader<msg::SessionRequest>> session_requests;
  std::unique_ptr<dds::Reader<msg::UserRequest>> user_requests;
  std::unique_ptr<dds::Reader<msg::AuditRequest>> audit_requests;
  std::unique_ptr<dds::Reader<msg::RobotStatus>> statuses;
  std::unique_ptr<dds::Reader<msg::TaskEvent>> events;
};

ServerNode::ServerNode(const dds::DdsOptions& options, RequestGate& gate, const Clock& clock)
    : impl_(std::make_unique<Impl>(options, gate, clock)) {}

ServerNode::~ServerNode() = default;

void ServerNode::run(const std::atomic<bool>& stop) {
  using namespace std::chrono_literals;
  impl_->publishChanged();
  while (!stop) {
    std::deque<Work> batch;
    {
      std::unique_lock lock(impl_->mutex);
      impl_->ready.wait_for(lock, 200ms, [&] { return !impl_->queue.empty() || stop; });
      batch.swap(impl_->queue);
    }
    impl_->handleAll(batch);
    impl_->service.tick(impl_->clock.now());
    impl_->publishChanged();
    if (batch.empty() && impl_->service.wantsImprovement()) {
      impl_->interrupt = false;
      {
        std::lock_guard lock(impl_->mutex);  // a request that came meanwhile goes first
        if (!impl_->queue.empty()) continue;
      }
      if (impl_->service.improve(impl_->clock.now(), &impl_->interrupt)) impl_->publishChanged();
    }
  }
}

}  // namespace cobot::server
