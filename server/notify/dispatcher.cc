#include "server/notify/dispatcher.h"

#include "common/log.h"

namespace cobot::notify {

NoticeDispatcher::NoticeDispatcher(store::TaskStore& store, MailTransport& transport, MailIdentity from,
                                   store::Backoff backoff, std::size_t max_per_round)
    : store_(store), transport_(transport), from_(std::move(from)), backoff_(backoff), max_per_round_(max_per_round) {}

DispatchSummary NoticeDispatcher::dispatchDue(TimeMs now) {
  // Two rounds at once would deliver the same notice twice.
  std::unique_lock lock(running_, std::try_to_lock);
  if (!lock.owns_lock()) return {};
  DispatchSummary summary;
  const auto due = store_.dueNotices(now, max_per_round_);
  for (std::size_t i = 0; i < due.size(); ++i) {
    const store::Notice& notice = due[i];
    DeliveryResult result;
    if (!isDeliverableAddress(notice.to_address)) {
      result = {DeliveryStatus::Rejected, "not a deliverable address: '" + notice.to_address + "'"};
    } else {
      const OutgoingMail mail{"notice-" + std::to_string(notice.id) + "-" + std::to_string(notice.created),
                              from_.address, notice.to_address, composeMessage(notice, from_)};
      try {
        result = transport_.deliver(mail);
      } catch (const std::exception& e) {
        // A transport that throws fails this notice only; it backs off like any failure.
        result = {DeliveryStatus::Rejected, std::string("transport error: ") + e.what()};
      }
    }
    if (result.status == DeliveryStatus::Delivered) {
      store_.markDelivered(notice.id, now);
      ++summary.delivered;
      log::info("notice {} to {} delivered: {}", notice.id, notice.to_address, notice.subject);
      continue;
    }
    store_.markFailed(notice.id, now, result.error, backoff_);
    ++summary.failed;
    log::warn("notice {} to {} not delivered (attempt {}): {}", notice.id, notice.to_address, notice.attempts + 1,
              result.error);
    if (result.status == DeliveryStatus::Unreachable) {
      summary.deferred = due.size() - i - 1;
      break;
    }
  }
  return summary;
}

}  // namespace cobot::notify
