#include "server/dds/server_node.h"

#include "common/dds/convert.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "common/log.h"

#include <algorithm>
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

// Replies go to the reply topic of the identity the request came from (topics.h). A writer per
// identity and kind, made on its first request; this many identities are kept, the least
// recently answered one is dropped beyond (a flood of made-up identities costs nothing lasting).
constexpr std::size_t kMaxReplyIdentities = 256;

struct RobotLost {
  std::string robot;
};
// A sample on a robot's own topic that claims to be about another robot: refused, and audited.
struct Forgery {
  std::string identity;  // the robot whose topic it came on
  std::string what;
  std::string detail;
};
// A request with the identity whose reply topic gets its reply.
template <typename Request>
struct Routed {
  Request request;
  std::string reply_to;
};
// The Invalid reply to a request the boundary refused (common/dds/validate.h).
using RefusedReply = std::variant<BookingReply, CancelReply, QueryReply, SessionReply, UserReply, AuditReply>;
using Work = std::variant<Routed<BookingRequest>, Routed<CancelRequest>, Routed<QueryRequest>, Routed<SessionRequest>,
                          Routed<UserRequest>, Routed<AuditRequest>, RobotStatus, TaskEvent, RobotLost, Forgery,
                          Routed<RefusedReply>>;

// Where a request came from, from the topic it arrived on, never from its content: on a robot's
// own request topic (which only that robot may write on a secure bus) it is the robot's dialog
// (`via_robot`, and the robot is the identity); on people's topics the identity is the one it
// names for its reply (a client that names another's only sends its reply where it cannot read it).
template <typename Request>
Request stamped(Request request, const std::string& robot, const std::string& reply_to) {
  request.identity = robot.empty() ? reply_to : robot;
  request.via_robot = robot;
  return request;
}

// A refused request is answered when it names whom to answer: Invalid, with the field and why.
template <typename Reply, typename Wire>
std::optional<RefusedReply> refusalOf(const Wire& w, const dds::WireError& e) {
  if (e.field == "client_id" || e.field == "request_id" || w.client_id().empty()) return std::nullopt;
  Reply reply{.client_id = w.client_id(), .request_id = w.request_id()};
  reply.status = ReplyStatus::Invalid;
  reply.reason = e.message();
  if constexpr (requires { reply.field; }) reply.field = e.field;
  return reply;
}

// The writers of one kind of reply, one per client identity.
template <typename Wire>
class ReplyWriters {
 public:
  ReplyWriters(dds::Node& node, const char* kind) : node_(node), kind_(kind) {}
  void write(const std::string& identity, const Wire& reply) {
    auto it = writers_.find(identity);
    if (it == writers_.end()) {
      if (writers_.size() >= kMaxReplyIdentities) evictOldest();
      it = writers_
               .emplace(identity, Entry{node_.writer<Wire>(dds::topics::reply(kind_, identity), dds::qos::kReply), 0})
               .first;
    }
    it->second.used = ++uses_;
    if (!it->second.writer->write(reply)) log::error("could not write a {} reply to '{}'", kind_, identity);
  }

 private:
  struct Entry {
    std::unique_ptr<dds::Writer<Wire>> writer;
    std::uint64_t used;
  };
  void evictOldest() {
    auto oldest = std::min_element(writers_.begin(), writers_.end(),
                                   [](const auto& a, const auto& b) { return a.second.used < b.second.used; });
    writers_.erase(oldest);
  }
  dds::Node& node_;
  const char* kind_;
  std::map<std::string, Entry> writers_;
  std::uint64_t uses_ = 0;
};
}  // namespace

struct ServerNode::Impl {
  Impl(const dds::DdsOptions& options, accounts::RequestGate& gate, const Clock& clock)
      : gate(gate),
        service(gate.booking()),
        clock(clock),
        node(options, "cobot-server"),
        booking_replies(node, dds::topics::kBooking),
        cancel_replies(node, dds::topics::kCancel),
        query_replies(node, dds::topics::kQuery),
        session_replies(node, dds::topics::kSession),
        user_replies(node, dds::topics::kUsers),
        audit_replies(node, dds::topics::kAudit) {
    using namespace dds;
    for (const auto& [id, state] : service.robots()) {
      if (!topics::validTopicPart(id))
        throw DdsError("robot id '" + id +
                       "' cannot name a topic: 1-64 letters, digits, '_', '.', '-', starting with a letter or digit");
    }
    for (const auto& [id, state] : service.robots())
      schedules[id] = node.writer<msg::RobotSchedule>(topics::robot(id, topics::kSchedule), qos::kSchedule);
    // People's requests name their reply identity; a robot's, on its own topics, are its own.
    listen<msg::BookingRequest, BookingRequest, BookingReply>(topics::kBooking, "");
    listen<msg::CancelRequest, CancelRequest, CancelReply>(topics::kCancel, "");
    listen<msg::QueryRequest, QueryRequest, QueryReply>(topics::kQuery, "");
    listen<msg::SessionRequest, SessionRequest, SessionReply>(topics::kSession, "");
    listen<msg::UserRequest, UserRequest, UserReply>(topics::kUsers, "");
    listen<msg::AuditRequest, AuditRequest, AuditReply>(topics::kAudit, "");
    // A robot's dialog books, cancels and asks for passers-by; it neither signs in nor administers.
    for (const auto& [id, state] : service.robots()) {
      listen<msg::BookingRequest, BookingRequest, BookingReply>(topics::kBooking, id);
      listen<msg::CancelRequest, CancelRequest, CancelReply>(topics::kCancel, id);
      listen<msg::QueryRequest, QueryRequest, QueryReply>(topics::kQuery, id);
      listenToRobot(id);
    }
  }

  template <typename Wire, typename Core, typename Reply>
  void listen(const char* kind, const std::string& robot) {
    const std::string topic = robot.empty() ? dds::topics::request(kind) : dds::topics::robotRequest(kind, robot);
    // Where the reply goes: a robot's requests to the robot, people's to the identity they name.
    auto route = [this, robot](const Wire& w) -> std::optional<std::string> {
      std::string reply_to = robot.empty() ? w.reply_to() : robot;
      if (dds::topics::validTopicPart(reply_to)) return reply_to;
      refuse("a request from client '{}' names no valid reply identity ('{}'): not answered", w.client_id(),
             w.reply_to());
      return std::nullopt;
    };
    auto reader = node.reader<Wire>(topic, dds::qos::kRequest, [this, route, robot](const Wire& w) {
      if (auto reply_to = route(w)) push(Routed<Core>{stamped(dds::fromWire<Core>(w), robot, *reply_to), *reply_to});
    });
    reader->onRefused([this, route](const Wire& w, const dds::WireError& e) {
      auto refusal = refusalOf<Reply>(w, e);
      auto reply_to = refusal ? route(w) : std::nullopt;
      if (reply_to) push(Routed<RefusedReply>{std::move(*refusal), std::move(*reply_to)});
    });
    requests.push_back(std::move(reader));
  }

  // A robot's status and events come on its own topics; on a secure bus only it may write them.
  void listenToRobot(const std::string& id) {
    using namespace dds;
    auto status = node.reader<msg::RobotStatus>(topics::robot(id, topics::kStatus), qos::kStatus,
                                                [this, id](const msg::RobotStatus& w) {
                                                  if (w.robot_id() != id)
                                                    return forged(id, "status", "names robot '" + w.robot_id() + "'");
                                                  push(fromWire<RobotStatus>(w));
                                                });
    status->onWriterLost([this, id](const msg::RobotStatus&) { push(RobotLost{id}); });
    statuses.push_back(std::move(status));
    events.push_back(node.reader<msg::TaskEvent>(
        topics::robot(id, topics::kTaskEvent), qos::kEvents, [this, id](const msg::TaskEvent& w) {
          if (w.robot_id() != id) return forged(id, "task event", "names robot '" + w.robot_id() + "'");
          push(fromWire<TaskEvent>(w));
        }));
  }

  // A sample that cannot be answered: logged, never acted on.
  template <typename... Args>
  void refuse(fmt::format_string<Args...> what, Args&&... args) {
    const long n = ++refused;
    if (worthTelling(n)) log::warn("refused ({} so far): {}", n, fmt::format(what, std::forward<Args>(args)...));
  }
  // A sample on robot `robot`'s topic about another: never acted on; logged and audited (by the worker).
  void forged(const std::string& robot, const std::string& what, const std::string& detail) {
    const long n = ++refused;
    if (worthTelling(n))
      push(
          Forgery{robot, what, detail + " on robot '" + robot + "'s topic (" + std::to_string(n) + " refused so far)"});
  }
  // The first refusals, then every 1000th: a flood must fill neither the log nor the audit.
  static bool worthTelling(long n) { return n <= 20 || n % 1000 == 0; }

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
          if constexpr (std::is_same_v<T, Routed<BookingRequest>>) {
            // Answered with the other bookings waiting with it, after their commit.
            bookings.push_back(item);
            if (bookings.size() >= kMaxBookingBatch) flushBookings();
          } else if constexpr (std::is_same_v<T, Routed<CancelRequest>>) {
            respond<CancelReply>(item, [&] { return gate.cancel(item.request, now); });
          } else if constexpr (std::is_same_v<T, Routed<QueryRequest>>) {
            respond<QueryReply>(item, [&] { return gate.query(item.request, now); });
          } else if constexpr (std::is_same_v<T, Routed<SessionRequest>>) {
            respond<SessionReply>(item, [&] { return gate.session(item.request, now); });
          } else if constexpr (std::is_same_v<T, Routed<UserRequest>>) {
            respond<UserReply>(item, [&] { return gate.manageUser(item.request, now); });
          } else if constexpr (std::is_same_v<T, Routed<AuditRequest>>) {
            respond<AuditReply>(item, [&] { return gate.audit(item.request, now); });
          } else if constexpr (std::is_same_v<T, RobotStatus>) {
            service.onStatus(item, now);
          } else if constexpr (std::is_same_v<T, TaskEvent>) {
            service.onEvent(item, now);
          } else if constexpr (std::is_same_v<T, Forgery>) {
            gate.accounts().recordForgery(item.identity, item.what, item.detail, now);
          } else if constexpr (std::is_same_v<T, Routed<RefusedReply>>) {
            writeRefusal(item.request, item.reply_to);
          } else {
            service.onRobotLost(item.robot, now);
          }
        },
        work);
  }

  void writeRefusal(const RefusedReply& refusal, const std::string& reply_to) {
    std::visit([&](const auto& reply) { send(reply_to, reply); }, refusal);
  }

  // Writes a reply to the reply topic of identity `to`.
  void send(const std::string& to, const BookingReply& r) {
    dds::convert(r, booking_wire);
    booking_replies.write(to, booking_wire);
  }
  void send(const std::string& to, const QueryReply& r) {
    dds::convert(r, query_wire);
    query_replies.write(to, query_wire);
  }
  void send(const std::string& to, const CancelReply& r) { cancel_replies.write(to, dds::toWire<msg::CancelReply>(r)); }
  void send(const std::string& to, const SessionReply& r) {
    session_replies.write(to, dds::toWire<msg::SessionReply>(r));
  }
  void send(const std::string& to, const UserReply& r) { user_replies.write(to, dds::toWire<msg::UserReply>(r)); }
  void send(const std::string& to, const AuditReply& r) { audit_replies.write(to, dds::toWire<msg::AuditReply>(r)); }

  // Books the waiting booking requests as one batch and writes their replies, which the core
  // hands out only after the batch's commit.
  void flushBookings() {
    if (bookings.empty()) return;
    std::vector<BookingRequest> batch;
    batch.reserve(bookings.size());
    for (const auto& b : bookings) batch.push_back(b.request);
    std::vector<BookingReply> replies;
    try {
      replies = gate.bookBatch(batch, clock.now());
    } catch (const std::exception& e) {
      log::error("a batch of {} bookings failed: {}", bookings.size(), e.what());
    }
    for (std::size_t i = 0; i < bookings.size(); ++i) {
      BookingReply reply;
      if (i < replies.size()) {
        reply = std::move(replies[i]);
      } else {
        reply = {.client_id = batch[i].client_id, .request_id = batch[i].request_id};
        reply.status = ReplyStatus::Error;
        reply.reason = "server error: the booking could not be processed";
      }
      send(bookings[i].reply_to, reply);
    }
    bookings.clear();
  }

  // Everything drained from the queue, in order: consecutive booking requests become one
  // batch; any other item first flushes the bookings before it, so each item sees the state
  // the items before it left.
  void handleAll(const std::deque<Work>& batch) {
    for (const auto& work : batch) {
      if (!std::holds_alternative<Routed<BookingRequest>>(work)) flushBookings();
      try {
        handle(work);
      } catch (const std::exception& e) {
        // A broken database or an internal error must not take the server down silently.
        log::error("request failed: {}", e.what());
      }
    }
    flushBookings();
  }

  // The core's reply to a request (an Error reply when the core fails), sent where it asked.
  template <typename Reply, typename Request, typename Body>
  void respond(const Routed<Request>& routed, Body&& body) {
    Reply reply;
    reply.client_id = routed.request.client_id;
    reply.request_id = routed.request.request_id;
    answer(reply, [&] { reply = body(); });
    send(routed.reply_to, reply);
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
      auto writer = schedules.find(schedule.robot);
      if (writer == schedules.end()) {
        log::error("no schedule topic for robot '{}'", schedule.robot);
        continue;
      }
      auto& wire = schedule_wire[schedule.robot];
      dds::convert(schedule, wire);
      if (!writer->second->write(wire))
        log::error("could not publish the schedule of {}", schedule.robot);
      else
        log::info("schedule of {} -> revision {} ({} tasks)", schedule.robot, schedule.revision, schedule.tasks.size());
    }
  }

  accounts::RequestGate& gate;
  BookingService& service;
  const Clock& clock;
  dds::Node node;
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<Work> queue;
  std::vector<Routed<BookingRequest>> bookings;  // taken from the queue, not yet booked (worker only)
  // Wire samples refilled for every write (worker only): constructing a generated type
  // registers every TypeObject of its IDL files again (fastddsgen 2.3 with -typeobject), tens
  // of microseconds each -- per reply, and per task of every schedule published.
  msg::BookingReply booking_wire;
  msg::QueryReply query_wire;
  std::map<std::string, msg::RobotSchedule> schedule_wire;
  std::atomic<bool> interrupt{false};
  std::atomic<long> refused{0};
  ReplyWriters<msg::BookingReply> booking_replies;  // worker only
  ReplyWriters<msg::CancelReply> cancel_replies;
  ReplyWriters<msg::QueryReply> query_replies;
  ReplyWriters<msg::SessionReply> session_replies;
  ReplyWriters<msg::UserReply> user_replies;
  ReplyWriters<msg::AuditReply> audit_replies;
  std::map<std::string, std::unique_ptr<dds::Writer<msg::RobotSchedule>>> schedules;
  // Readers last: their callbacks use the members above.
  std::vector<std::unique_ptr<dds::ReaderBase>> requests;
  std::vector<std::unique_ptr<dds::Reader<msg::RobotStatus>>> statuses;
  std::vector<std::unique_ptr<dds::Reader<msg::TaskEvent>>> events;
};

ServerNode::ServerNode(const dds::DdsOptions& options, accounts::RequestGate& gate, const Clock& clock)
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
