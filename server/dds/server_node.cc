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
// The Invalid reply to a request the boundary refused (common/dds/validate.h).
using Refusal = std::variant<BookingReply, CancelReply, QueryReply>;
using Work = std::variant<BookingRequest, CancelRequest, QueryRequest, RobotStatus, TaskEvent, RobotLost, Refusal>;

// A refused request is answered when it names whom to answer: Invalid, with the field and why.
template <typename Reply, typename Wire>
std::optional<Refusal> refusalOf(const Wire& w, const dds::WireError& e) {
  if (e.field == "client_id" || e.field == "request_id" || w.client_id().empty()) return std::nullopt;
  Reply reply{.client_id = w.client_id(), .request_id = w.request_id()};
  reply.status = ReplyStatus::Invalid;
  reply.reason = e.message();
  if constexpr (std::is_same_v<Reply, BookingReply>) reply.field = e.field;
  return reply;
}
}  // namespace

struct ServerNode::Impl {
  Impl(const dds::DdsOptions& options, BookingService& service, const Clock& clock)
      : service(service), clock(clock), node(options, "cobot-server") {
    using namespace dds;
    booking_replies = node.writer<msg::BookingReply>(topics::kBookingReply, qos::kRequest);
    cancel_replies = node.writer<msg::CancelReply>(topics::kCancelReply, qos::kRequest);
    query_replies = node.writer<msg::QueryReply>(topics::kQueryReply, qos::kRequest);
    schedules = node.writer<msg::RobotSchedule>(topics::kRobotSchedule, qos::kSchedule);
    booking_requests = node.reader<msg::BookingRequest>(topics::kBookingRequest, qos::kRequest,
        [this](const msg::BookingRequest& w) { push(fromWire<BookingRequest>(w)); });
    cancel_requests = node.reader<msg::CancelRequest>(topics::kCancelRequest, qos::kRequest,
        [this](const msg::CancelRequest& w) { push(fromWire<CancelRequest>(w)); });
    query_requests = node.reader<msg::QueryRequest>(topics::kQueryRequest, qos::kRequest,
        [this](const msg::QueryRequest& w) { push(fromWire<QueryRequest>(w)); });
    statuses = node.reader<msg::RobotStatus>(topics::kRobotStatus, qos::kStatus,
        [this](const msg::RobotStatus& w) { push(fromWire<RobotStatus>(w)); });
    statuses->onWriterLost([this](const msg::RobotStatus& last) {
      push(RobotLost{fromWire<RobotStatus>(last).robot});
    });
    events = node.reader<msg::TaskEvent>(topics::kTaskEvent, qos::kEvents,
        [this](const msg::TaskEvent& w) { push(fromWire<TaskEvent>(w)); });
    booking_requests->onRefused([this](const auto& w, const auto& e) { pushRefusal(refusalOf<BookingReply>(w, e)); });
    cancel_requests->onRefused([this](const auto& w, const auto& e) { pushRefusal(refusalOf<CancelReply>(w, e)); });
    query_requests->onRefused([this](const auto& w, const auto& e) { pushRefusal(refusalOf<QueryReply>(w, e)); });
  }

  void pushRefusal(std::optional<Refusal> refusal) {
    if (refusal) push(std::move(*refusal));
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
            CancelReply reply{.client_id = item.client_id, .request_id = item.request_id};
            answer(reply, [&] { reply = service.cancel(item, now); });
            cancel_replies->write(dds::toWire<msg::CancelReply>(reply));
          } else if constexpr (std::is_same_v<T, QueryRequest>) {
            QueryReply reply{.client_id = item.client_id, .request_id = item.request_id};
            answer(reply, [&] { reply = service.query(item, now); });
            dds::convert(reply, query_wire);
            query_replies->write(query_wire);
          } else if constexpr (std::is_same_v<T, RobotStatus>) {
            service.onStatus(item, now);
          } else if constexpr (std::is_same_v<T, TaskEvent>) {
            service.onEvent(item, now);
          } else if constexpr (std::is_same_v<T, Refusal>) {
            writeRefusal(item);
          } else {
            service.onRobotLost(item.robot, now);
          }
        },
        work);
  }

  void writeRefusal(const Refusal& refusal) {
    if (const auto* b = std::get_if<BookingReply>(&refusal)) {
      booking_replies->write(dds::toWire<msg::BookingReply>(*b));
    } else if (const auto* c = std::get_if<CancelReply>(&refusal)) {
      cancel_replies->write(dds::toWire<msg::CancelReply>(*c));
    } else {
      dds::convert(std::get<QueryReply>(refusal), query_wire);
      query_replies->write(query_wire);
    }
  }

  // Books the waiting booking requests as one batch and writes their replies, which the core
  // hands out only after the batch's commit.
  void flushBookings() {
    if (bookings.empty()) return;
    std::vector<BookingReply> replies;
    try {
      replies = service.bookBatch(bookings, clock.now());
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
  std::unique_ptr<dds::Writer<msg::RobotSchedule>> schedules;
  std::unique_ptr<dds::Reader<msg::BookingRequest>> booking_requests;
  std::unique_ptr<dds::Reader<msg::CancelRequest>> cancel_requests;
  std::unique_ptr<dds::Reader<msg::QueryRequest>> query_requests;
  std::unique_ptr<dds::Reader<msg::RobotStatus>> statuses;
  std::unique_ptr<dds::Reader<msg::TaskEvent>> events;
};

ServerNode::ServerNode(const dds::DdsOptions& options, BookingService& service, const Clock& clock)
    : impl_(std::make_unique<Impl>(options, service, clock)) {}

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
