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
        query(node, channel(node, topics::kQuery, id, robot), id) {
    // A robot's dialog neither signs in nor administers: its permissions grant it only the three above.
    if (!robot.empty()) return;
    session.emplace(node, channel(node, topics::kSession, id, robot), id);
    users.emplace(node, channel(node, topics::kUsers, id, robot), id);
    audit.emplace(node, channel(node, topics::kAudit, id, robot), id);
  }
  RequestClient<msg::BookingRequest, msg::BookingReply> booking;
  RequestClient<msg::CancelRequest, msg::CancelReply> cancel;
  RequestClient<msg::QueryRequest, msg::QueryReply> query;
  std::optional<RequestClient<msg::SessionRequest, msg::SessionReply>> session;
  std::optional<RequestClient<msg::UserRequest, msg::UserReply>> users;
  std::optional<RequestClient<msg::AuditRequest, msg::AuditReply>> audit;
  std::string token;

  // The core request with the client's token when it has none, sent; the reply in core types.
  template <typename CoreReply, typename WireRequest, typename WireReply, typename CoreRequest>
  std::optional<CoreReply> call(RequestClient<WireRequest, WireReply>& client, CoreRequest request,
                                std::chrono::milliseconds timeout) {
    if (request.token.empty()) request.token = token;
    auto reply = client.call(toWire<WireRequest>(request), timeout);
    if (!reply) return std::nullopt;
    return fromWire<CoreReply>(*reply);
  }
};

FleetClient::FleetClient(Node& node, const std::string& client_prefix, const std::string& robot)
    : impl_(std::make_unique<Impl>(node, makeClientId(client_prefix), robot)) {}

FleetClient::~FleetClient() = default;

const std::string& FleetClient::clientId() const { return impl_->booking.clientId(); }

bool FleetClient::waitForServer(std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::max(std::chrono::milliseconds(0),
                    std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
  };
  return impl_->query.waitForServer(left()) && impl_->booking.waitForServer(left()) &&
         impl_->cancel.waitForServer(left()) && (!impl_->session || impl_->session->waitForServer(left()));
}

std::optional<BookingReply> FleetClient::book(BookingRequest request, std::chrono::milliseconds timeout) {
  return impl_->call<BookingReply>(impl_->booking, std::move(request), timeout);
}

std::optional<CancelReply> FleetClient::cancel(CancelRequest request, std::chrono::milliseconds timeout) {
  return impl_->call<CancelReply>(impl_->cancel, std::move(request), timeout);
}

std::optional<QueryReply> FleetClient::query(QueryRequest request, std::chrono::milliseconds timeout) {
  return impl_->call<QueryReply>(impl_->query, std::move(request), timeout);
}

std::optional<SessionReply> FleetClient::login(const std::string& user, const std::string& password,
                                               std::chrono::milliseconds timeout) {
  SessionRequest request{.op = SessionOp::Login, .user = user, .password = password};
  if (!impl_->session) return std::nullopt;
  auto reply = impl_->session->call(toWire<msg::SessionRequest>(request), timeout);
  if (!reply) return std::nullopt;
  auto core = fromWire<SessionReply>(*reply);
  if (core.status == ReplyStatus::Success) impl_->token = core.token;
  return core;
}

std::optional<SessionReply> FleetClient::logout(std::chrono::milliseconds timeout, const std::string& token) {
  SessionRequest request{.op = SessionOp::Logout, .token = token.empty() ? impl_->token : token};
  if (!impl_->session) return std::nullopt;
  auto reply = impl_->session->call(toWire<msg::SessionRequest>(request), timeout);
  if (!reply) return std::nullopt;
  if (request.token == impl_->token) impl_->token.clear();
  return fromWire<SessionReply>(*reply);
}

std::optional<UserReply> FleetClient::manageUser(UserRequest request, std::chrono::milliseconds timeout) {
  if (!impl_->users) return std::nullopt;
  return impl_->call<UserReply>(*impl_->users, std::move(request), timeout);
}

std::optional<AuditReply> FleetClient::audit(AuditRequest request, std::chrono::milliseconds timeout) {
  if (!impl_->audit) return std::nullopt;
  return impl_->call<AuditReply>(*impl_->audit, std::move(request), timeout);
}

void FleetClient::useToken(std::string token) { impl_->token = std::move(token); }

const std::string& FleetClient::token() const { return impl_->token; }

}  // namespace cobot::dds
