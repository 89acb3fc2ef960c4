#include "common/dds/fleet_client.h"

#include "common/dds/convert.h"
#include "common/dds/request_reply.h"
#include "common/dds/topics.h"

namespace cobot::dds {

struct FleetClient::Impl {
  Impl(Node& node, const std::string& id)
      : booking(node, topics::kBookingRequest, topics::kBookingReply, id),
        cancel(node, topics::kCancelRequest, topics::kCancelReply, id),
        query(node, topics::kQueryRequest, topics::kQueryReply, id) {}
  RequestClient<msg::BookingRequest, msg::BookingReply> booking;
  RequestClient<msg::CancelRequest, msg::CancelReply> cancel;
  RequestClient<msg::QueryRequest, msg::QueryReply> query;
};

FleetClient::FleetClient(Node& node, const std::string& client_prefix)
    : impl_(std::make_unique<Impl>(node, makeClientId(client_prefix))) {}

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
