// Drains the store's outbox: composes each due notice, hands it to the transport, and records
// the outcome. A failed notice stays in the outbox with its error and is retried after an
// exponential back-off, so nothing is lost while the mail server is down. The server calls
// dispatchDue(now) periodically; one call attempts at most max_per_round notices and stops at
// the first unreachable server, so a dead server costs one connect timeout per call.
#pragma once

#include "common/time.h"
#include "server/notify/message.h"
#include "server/notify/transport.h"
#include "server/store/task_store.h"

#include <cstddef>
#include <mutex>

namespace cobot::notify {

struct DispatchSummary {
  std::size_t delivered = 0;
  std::size_t failed = 0;    // attempted and not delivered
  std::size_t deferred = 0;  // due but not attempted (the server was unreachable)
};

class NoticeDispatcher {
 public:
  NoticeDispatcher(store::TaskStore& store, MailTransport& transport, MailIdentity from, store::Backoff backoff = {},
                   std::size_t max_per_round = 20);

  // Safe from any thread; a call made while another is running returns at once, empty.
  DispatchSummary dispatchDue(TimeMs now);

 private:
  store::TaskStore& store_;
  MailTransport& transport_;
  MailIdentity from_;
  store::Backoff backoff_;
  std::size_t max_per_round_;
  std::mutex running_;
};

}  // namespace cobot::notify
