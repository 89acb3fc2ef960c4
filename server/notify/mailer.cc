#include "server/notify/mailer.h"

#include "common/log.h"

#include <thread>

namespace cobot::notify {

Mailer::Mailer(NoticeDispatcher& dispatcher, store::TaskStore& store, MailerOptions options)
    : dispatcher_(dispatcher), store_(store), options_(options) {}

bool Mailer::round(TimeMs now) {
  const bool forget = rounds_++ % options_.forget_every == 0;
  try {
    dispatcher_.dispatchDue(now);
    if (forget) store_.forgetRepliesBefore(now - options_.forget_after);
    if (failures_in_a_row_ > 0) log::info("mailer: working again after {} failed rounds", failures_in_a_row_);
    failures_in_a_row_ = 0;
    return true;
  } catch (const std::exception& e) {
    ++failures_in_a_row_;
    std::uint64_t held = 0;
    if (throttle_.admit("round", held))
      log::error("mailer: round failed ({} in a row), next in {} ms: {}{}", failures_in_a_row_, nextDelay().count(),
                 e.what(), log::heldBack(held));
    return false;
  }
}

std::chrono::milliseconds Mailer::nextDelay() const {
  if (failures_in_a_row_ == 0) return options_.period;
  return std::chrono::milliseconds(options_.backoff.delayAfter(failures_in_a_row_));
}

void Mailer::run(const Clock& clock, const std::atomic<bool>& stop) {
  while (!stop) {
    round(clock.now());
    const auto until = std::chrono::steady_clock::now() + nextDelay();
    while (!stop && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

}  // namespace cobot::notify
