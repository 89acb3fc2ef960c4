#include "common/booking.h"

namespace cobot {

std::string_view toString(BookingMode mode) {
  switch (mode) {
    case BookingMode::Window: return "window";
    case BookingMode::Now: return "now";
    case BookingMode::AfterCurrent: return "after-current";
  }
  return "?";
}

std::string_view toString(ReplyStatus status) {
  switch (status) {
    case ReplyStatus::Success: return "success";
    case ReplyStatus::Invalid: return "invalid";
    case ReplyStatus::Infeasible: return "infeasible";
    case ReplyStatus::Unauthorized: return "unauthorized";
    case ReplyStatus::NotFound: return "not-found";
    case ReplyStatus::Error: return "error";
  }
  return "?";
}

int exitCodeFor(ReplyStatus status) {
  switch (status) {
    case ReplyStatus::Success: return kExitSuccess;
    case ReplyStatus::Invalid: return kExitInvalid;
    case ReplyStatus::Infeasible: return kExitInfeasible;
    case ReplyStatus::Unauthorized: return kExitUnauthorized;
    case ReplyStatus::NotFound: return kExitNotFound;
    case ReplyStatus::Error: return kExitError;
  }
  return kExitError;
}

}  // namespace cobot
