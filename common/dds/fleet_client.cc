#include "common/dds/fleet_client.h"

#include "common/dds/convert.h"
#include "common/dds/request_reply.h"
#include "common/dds/topics.h"

namespace cobot::dds {

namespace {

// Where a client's requests of one kind go and where its replies come from.
RequestChannel channel(const Node& node, const char* kind, const std::string& client_id, const std::string& robot) {
  if (!robot.empty()) return {topics::robotRequest(kind, robot), topics::reply(kind, robot), robot};
  // Without an identity (an unsecured profile and no --identity) the process is its own.
  const std::string& me = node.identity().empty() ? client_id : node.identity();
  return {topics::request(kind), topics::reply(kind, me), me};
}

}  // namespace

struct FleetClient::Impl {
  Impl(Node& node, const std::string& id, const std::string& robot)
      : booking(node, channel(node, topics::kBooking, id, robot), id),
        cancel(node, channel(node, topics::kCancel, id, robot), id),
        query(node, channel(node, topics::kQuery, id, robot), id) {}
  RequestClient<msg::BookingRequest, msg::BookingReply> booking;
  RequestClient<msg::CancelRequest, msg::CancelReply> cancel;
  RequestClient<msg::QueryRequest, msg::QueryReply> query;
};

FleetClient::FleetClient(Node& node, const std::string& client_prefix, const std::string& robot)
    : impl_(std::make_unique<Impl>(node, makeClientId(client_prefix), robot)) {}

FleetClient::~FleetClient() = default;

const std::string& FleetClient::clientId() const { return impl_->booking.clientId(); }

bool FleetClient::waitForServer(std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::max(std::chrono::milliseconds(0), std::chrono::duration_cast<std::chrono::milliseconds>(
                                                      deadline - std::chrono::steady_clock::now()));
  };
  return impl_->query.waitForServer(left()) && impl_->booking.waitForServer(left()) &&
         impl_->cancel.waitForServer(left());
}

std::optional<BookingReply> FleetClient::book(BookingRequest request, std::chrono::milliseconds timeout) {
  auto reply = impl_->booking.call(toWire<msg::BookingRequest>(request), timeout);
  if (!reply) return std::nullopt;
  return fromWire<BookingReply>(*reply);
}

std::optional<CancelReply> FleetClient::cancel(CancelRequest request, std::chrono::milliseconds timeout) {
  auto reply = impl_->cancel.call(toWire<msg::CancelRequest>(request), timeout);
  if (!reply) return std::nullopt;
  return fromWire<CancelReply>(*reply);
}

std::optional<QueryReply> FleetClient::query(QueryRequest request, std::chrono::milliseconds timeout) {
  auto reply = impl_->query.call(toWire<msg::QueryRequest>(request), timeout);
  if (!reply) return std::nullopt;
  return fromWire<QueryReply>(*reply);
}

}  // namespace cobot::dds
