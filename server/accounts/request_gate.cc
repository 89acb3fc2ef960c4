#include "server/accounts/request_gate.h"

#include "common/accounts.h"
#include "common/log.h"
#include "common/text.h"

#include <algorithm>

namespace cobot::accounts {
namespace {

bool sameName(std::string_view a, std::string_view b) { return equalsIgnoringAsciiCase(a, b); }

template <typename Reply, typename Request>
Reply refusedReply(const Request& request, const Refusal& refusal) {
  Reply r;
  r.client_id = request.client_id;
  r.request_id = request.request_id;
  r.status = refusal.status;
  r.reason = refusal.reason;
  if constexpr (requires { r.field; }) r.field = refusal.field;
  return r;
}

}  // namespace

RequestGate::RequestGate(server::BookingService& booking, AccountService& accounts)
    : booking_(booking), accounts_(accounts) {
  booking_.onForgery([this](const std::string& identity, const std::string& what, const std::string& detail,
                            TimeMs now) { accounts_.recordForgery(identity, what, detail, now); });
}

template <typename Request>
std::variant<Caller, Refusal> RequestGate::callerOf(const Request& request, TimeMs now) const {
  if (!request.via_robot.empty()) {
    if (!request.token.empty())
      return Refusal{ReplyStatus::Invalid, "token: a request through a robot's dialog carries none", "token"};
    return Caller{"", false, "", request.identity, request.via_robot};
  }
  auto who = accounts_.authenticate(request.token, now);
  if (auto* caller = std::get_if<Caller>(&who)) caller->identity = request.identity;
  return who;
}

void RequestGate::refused(const std::string& who, const std::string& identity, const std::string& robot,
                          const std::string& what, const Refusal& refusal, TimeMs now) {
  if (refusal.status != ReplyStatus::Unauthorized) return;  // invalid input is no refusal of rights
  log::warn("refused {} from {}{}: {}", what, identity, who.empty() ? "" : " (" + who + ")", refusal.reason);
  accounts_.record(
      {.kind = "refused", .who = who, .identity = identity, .robot = robot, .detail = what + ": " + refusal.reason},
      now);
}

std::variant<BookingRequest, Refusal> RequestGate::admit(const BookingRequest& request, TimeMs now) {
  auto who = callerOf(request, now);
  if (auto* refusal = std::get_if<Refusal>(&who)) return *refusal;
  const Caller& caller = std::get<Caller>(who);
  BookingRequest admitted = request;
  if (!caller.via_robot.empty()) {
    // A robot's dialog books on that robot, now or after its current task, for the passer-by
    // (the name they gave, or the dialog's guest name).
    if (request.mode == BookingMode::Window || request.robot != caller.via_robot)
      return Refusal{
          ReplyStatus::Unauthorized,
          "a robot's dialog books only on its own robot (" + caller.via_robot + "), now or after its current task", ""};
    return admitted;
  }
  Task& t = admitted.task;
  if (t.owner_name.empty() || sameName(t.owner_name, caller.name)) {
    t.owner_name = caller.name;
    if (t.owner_email.empty())
      if (const auto account = accounts_.find(caller.name)) t.owner_email = account->user.email;
  } else if (!caller.administrator) {
    return Refusal{ReplyStatus::Unauthorized,
                   "only an administrator may book for someone else ('" + t.owner_name + "'); you are signed in as '" +
                       caller.name + "'",
                   "owner_name"};
  }
  return admitted;
}

std::vector<BookingReply> RequestGate::bookBatch(const std::vector<BookingRequest>& requests, TimeMs now) {
  std::vector<BookingReply> replies(requests.size());
  std::vector<BookingRequest> accepted;
  std::vector<std::size_t> positions;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    auto admitted = admit(requests[i], now);
    if (auto* refusal = std::get_if<Refusal>(&admitted)) {
      refused("", requests[i].identity, requests[i].via_robot, "booking", *refusal, now);
      replies[i] = refusedReply<BookingReply>(requests[i], *refusal);
      continue;
    }
    accepted.push_back(std::move(std::get<BookingRequest>(admitted)));
    positions.push_back(i);
  }
  if (accepted.empty()) return replies;
  auto booked = booking_.bookBatch(accepted, now);
  for (std::size_t k = 0; k < positions.size() && k < booked.size(); ++k) replies[positions[k]] = std::move(booked[k]);
  return replies;
}

CancelReply RequestGate::cancel(const CancelRequest& request, TimeMs now) {
  const std::string what = "cancel of " + (request.task_id ? "task " + std::to_string(request.task_id)
                                                           : "the current task of " + request.robot);
  auto who = callerOf(request, now);
  if (auto* refusal = std::get_if<Refusal>(&who)) {
    refused("", request.identity, request.via_robot, what, *refusal, now);
    return refusedReply<CancelReply>(request, *refusal);
  }
  const Caller& caller = std::get<Caller>(who);
  // What the passer-by said is only read through a robot; it goes into logs and the audit.
  std::optional<FieldError> said;
  if (!caller.via_robot.empty() && !request.requester.empty()) said = checkUserName("requester", request.requester);
  if (!said && !caller.via_robot.empty() && request.pin.size() > kMaxPin)
    said = FieldError{"pin", "too long: a PIN is at most " + std::to_string(kMaxPin) + " digits"};
  if (said) return refusedReply<CancelReply>(request, {ReplyStatus::Invalid, said->message(), said->field});
  if (!caller.via_robot.empty() && (request.task_id != 0 || request.robot != caller.via_robot)) {
    const Refusal refusal{ReplyStatus::Unauthorized, "a robot's dialog cancels only its own robot's current task", ""};
    refused(request.requester, request.identity, caller.via_robot, what, refusal, now);
    return refusedReply<CancelReply>(request, refusal);
  }
  std::optional<server::CancelVerdict> verdict;
  CancelReply reply = booking_.cancel(request, now, [&](const Task& task) {
    verdict = accounts_.mayCancel(caller, request, task, now);
    return *verdict;
  });
  // The audit log hears of every decided cancel: one done, or one refused.
  if (verdict && (!verdict->allowed || reply.status == ReplyStatus::Success)) {
    const std::string task = "task " + std::to_string(reply.task_id) + " of '" + reply.owner_name + "'";
    accounts_.record(
        {.kind = verdict->allowed ? "cancel" : "cancel-refused",
         .who = caller.via_robot.empty() ? caller.name : request.requester,
         .identity = request.identity,
         .robot = caller.via_robot,
         .detail = verdict->allowed ? task + " cancelled by " + verdict->by : task + ": " + verdict->reason},
        now);
  }
  return reply;
}

QueryReply RequestGate::query(const QueryRequest& request, TimeMs now) {
  if (request.kind == QueryKind::Ping) return booking_.query(request, now);
  const std::string what = request.kind == QueryKind::Tasks ? "task list" : "user list";
  auto who = callerOf(request, now);
  if (auto* refusal = std::get_if<Refusal>(&who)) {
    refused("", request.identity, request.via_robot, what, *refusal, now);
    return refusedReply<QueryReply>(request, *refusal);
  }
  const Caller& caller = std::get<Caller>(who);
  if (!caller.via_robot.empty()) {
    const Refusal refusal{ReplyStatus::Unauthorized, "a robot's dialog cannot list tasks or users", ""};
    refused("", request.identity, caller.via_robot, what, refusal, now);
    return refusedReply<QueryReply>(request, refusal);
  }
  QueryReply reply = booking_.query(request, now);
  if (caller.administrator) return reply;
  // Others' addresses and messages are theirs and the administrators'.
  for (Task& t : reply.tasks)
    if (!sameName(t.owner_name, caller.name)) {
      t.owner_email.clear();
      t.message.clear();
    }
  for (UserInfo& u : reply.users)
    if (!sameName(u.name, caller.name)) u.email.clear();
  return reply;
}

}  // namespace cobot::accounts
