// The seam through which the booking core asks whether a cancel is allowed: the core finds the
// task, the caller's authorizer (server/accounts, from the signed-in user or the dialog policy)
// decides on it. The core itself never decides on a typed name.
#pragma once

#include "common/task.h"

#include <functional>
#include <string>

namespace cobot::server {

struct CancelVerdict {
  bool allowed = false;
  std::string by;      // who cancels, as the task's log and the owner's notice name them
  std::string reason;  // refused: why, for the reply
  std::string field;   // refused: the request field that would change it ("pin"), if any
};

using CancelAuthorizer = std::function<CancelVerdict(const Task& task)>;

}  // namespace cobot::server
