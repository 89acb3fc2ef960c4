// Every client request passes here before the booking core sees it: its token is checked
// (AccountService), and what the caller may do is decided. A signed-in user books as themself
// (an administrator for anyone), cancels their own tasks (an administrator anyone's), and
// lists tasks and users (others' email addresses and messages only for administrators). A
// request that a robot's dialog makes (via_robot, set by the adapter) carries no token: it may
// book on that robot for the passer-by and cancel under the dialog policy, nothing else. A ping
// needs nothing. Cancels and refusals go into the audit log.
//
// Pure, single-threaded like the cores it fronts.
#pragma once

#include "server/accounts/account_service.h"
#include "server/booking/booking_service.h"

#include <vector>

namespace cobot::accounts {

class RequestGate {
 public:
  // Both must outlive the gate.
  RequestGate(server::BookingService& booking, AccountService& accounts);

  AccountService& accounts() { return accounts_; }
  server::BookingService& booking() { return booking_; }

  // As BookingService::bookBatch: the accepted requests are booked as one batch, in order;
  // the refused ones are answered without it. Replies in request order.
  std::vector<BookingReply> bookBatch(const std::vector<BookingRequest>& requests, TimeMs now);
  CancelReply cancel(const CancelRequest& request, TimeMs now);
  QueryReply query(const QueryRequest& request, TimeMs now);
  SessionReply session(const SessionRequest& request, TimeMs now) { return accounts_.session(request, now); }
  UserReply manageUser(const UserRequest& request, TimeMs now) { return accounts_.manageUser(request, now); }
  AuditReply audit(const AuditRequest& request, TimeMs now) { return accounts_.audit(request, now); }

 private:
  // The caller of a request that carries `token`, or why it is refused.
  template <typename Request>
  std::variant<Caller, Refusal> callerOf(const Request& request, TimeMs now) const;
  // The request as it may be booked (the owner settled), or why it may not be.
  std::variant<BookingRequest, Refusal> admit(const BookingRequest& request, TimeMs now);
  void refused(const std::string& who, const std::string& identity, const std::string& robot, const std::string& what,
               const Refusal& refusal, TimeMs now);

  server::BookingService& booking_;
  AccountService& accounts_;
};

}  // namespace cobot::accounts
