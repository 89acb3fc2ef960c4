// What the server tells a task's owner by email: that the task was cancelled (the paper's
// SendCancelNotice: who cancelled which task, and when), that it failed, or that a re-plan
// found no place for it any more. Each returns the notice to put into the store's outbox, or
// nothing when the task has no owner email to write to.
#pragma once

#include "common/task.h"
#include "common/time.h"
#include "server/store/task_store.h"

#include <optional>
#include <string>
#include <string_view>

namespace cobot::notify {

// "deliver 'coffee' from 7401 to 7405", "go to 7405", ...
std::string describeTask(const Task& task);

std::optional<store::NewNotice> cancelNotice(const Task& task, std::string_view cancelled_by, TimeMs when);
std::optional<store::NewNotice> failedNotice(const Task& task, std::string_view reason, TimeMs when);
// `earliest`: when the task would fit again, if the scheduler found such a time.
std::optional<store::NewNotice> infeasibleNotice(const Task& task, std::string_view reason, TimeMs when,
                                                 std::optional<TimeMs> earliest = std::nullopt);

}  // namespace cobot::notify
