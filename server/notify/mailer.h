// The server's mailer thread: round after round it delivers the due notices (NoticeDispatcher)
// and, every `forget_every` rounds, forgets remembered replies older than `forget_after` (a client
// repeats a request within seconds, never a day later). A round that fails -- a store error, an
// exception from a transport -- is caught and logged (at a limited rate), and the next round
// comes after an exponential back-off instead of `period`: a fault here never ends the server,
// and a store that stays broken is not hammered.
#pragma once

#include "common/throttle.h"
#include "common/time.h"
#include "server/notify/dispatcher.h"
#include "server/store/task_store.h"

#include <atomic>
#include <chrono>

namespace cobot::notify {

struct MailerOptions {
  std::chrono::milliseconds period{1000};     // wall time between rounds that went well
  store::Backoff backoff{1000, 2.0, 60'000};  // wall ms after the n-th failed round in a row
  TimeMs forget_after = 24 * kHourMs;         // fleet time
  int forget_every = 600;                     // rounds
};

class Mailer {
 public:
  // `dispatcher` and `store` must outlive the mailer.
  Mailer(NoticeDispatcher& dispatcher, store::TaskStore& store, MailerOptions options = {});

  // One round at fleet time `now`; false when it failed (its exception caught and logged).
  bool round(TimeMs now);
  // Rounds on `clock`'s time until `stop`, each nextDelay() of wall time after the last.
  void run(const Clock& clock, const std::atomic<bool>& stop);

  int failuresInARow() const { return failures_in_a_row_; }
  // What run() waits before the next round: `period`, or the back-off after failures.
  std::chrono::milliseconds nextDelay() const;

 private:
  NoticeDispatcher& dispatcher_;
  store::TaskStore& store_;
  MailerOptions options_;
  int rounds_ = 0;
  int failures_in_a_row_ = 0;
  log::Throttle throttle_;
};

}  // namespace cobot::notify
