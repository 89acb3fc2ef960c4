#include "robot/dialog/request_handler.h"

#include "robot/dialog/knowledge_base.h"

namespace cobot::dialog {
namespace {

// The paper's Table 1 quotes the user's words with typographic quotes.
constexpr std::string_view kOpenQuote = "\u201C";
constexpr std::string_view kCloseQuote = "\u201D";

std::string objectWords(const std::string& object) { return "the " + object; }

std::string stopsToSpeech(const std::vector<TaskStop>& stops, const Map& map, StopAction action,
                          std::string_view preposition) {
  std::string out;
  for (const auto& s : stops) {
    if (s.action != action) continue;
    if (!out.empty()) out += " and ";
    out += objectWords(s.object) + " " + std::string(preposition) + " " + placeLabel(map, s.place);
  }
  return out;
}

}  // namespace

RequestHandler::RequestHandler(SchedulingAgent& agent, const Map& map, HandlerOptions options)
    : agent_(agent), map_(map), options_(std::move(options)) {}

std::string RequestHandler::spokenPlace(const std::string& id, const std::string& phrase) const {
  const std::string label = placeLabel(map_, id);
  const std::string said = normalizePhrase(phrase);
  if (said.empty() || phrase == kHere || said == normalizePhrase(label) || said == normalizePhrase(id)) return label;
  return std::string(kOpenQuote) + phrase + std::string(kCloseQuote) + ", " + label;
}

std::string RequestHandler::taskToSpeech(const Task& task, const std::string& destination_phrase,
                                         const std::string& start_phrase) const {
  const std::string to = spokenPlace(task.destination, destination_phrase);
  switch (task.type) {
    case TaskType::GoToLocation: return "Going to " + to;
    case TaskType::Telepresence: return "Going to " + to + " for telepresence";
    case TaskType::DeliverMessage: return "Delivering your message to " + to;
    case TaskType::DeliverObject: {
      if (task.object == kEscortObject) return "Taking you to " + to;
      if (task.object == kHandedObject) return "Bringing it to " + to;
      const bool here = start_phrase.empty() || start_phrase == kHere;
      return "Bringing " + objectWords(task.object) +
             (here ? "" : " from " + spokenPlace(task.start_location, start_phrase)) + " to " + to;
    }
    case TaskType::MultiObjectDeliver:
      return "Delivering " + stopsToSpeech(task.stops, map_, StopAction::Dropoff, "to");
  }
  return "Working on your task";
}

std::string RequestHandler::onMyWay(const Task& task, bool carrying) const {
  const std::string to = placeLabel(map_, task.destination);
  switch (task.type) {
    case TaskType::GoToLocation: return "to " + to;
    case TaskType::Telepresence: return "to a telepresence session in " + to;
    case TaskType::DeliverMessage: return "to deliver a message to " + to;
    case TaskType::DeliverObject:
      if (task.object == kEscortObject) return "to take a visitor to " + to;
      if (carrying) return "to deliver " + objectWords(task.object) + " to " + to;
      return "to pick up " + objectWords(task.object) + " at " + placeLabel(map_, task.start_location) + " for " + to;
    case TaskType::MultiObjectDeliver: {
      const std::string drops = stopsToSpeech(task.stops, map_, StopAction::Dropoff, "to");
      return "to deliver " + (drops.empty() ? std::string("several objects") : drops);
    }
  }
  return "to my next task";
}

Reply RequestHandler::trySchedule(Task task, BookingMode mode, const GroundedRequest& request, const RobotContext& t0) {
  const BookResult response = agent_.book(task, mode, t0.robot);
  if (!response.success) return {{"I am sorry I cannot schedule this task."}};
  const std::string speech = taskToSpeech(task, request.destination_phrase, request.start_phrase);
  if (mode == BookingMode::Now) return {{speech + "."}};
  return {{speech + " after I finish my current task."}};
}

Reply RequestHandler::handle(const GroundedRequest& request, const RobotContext& t0, TimeMs now) {
  switch (request.action) {
    case Intent::NewTaskNow:
    case Intent::NewTaskLater: {
      // The dialog asks the speaker's name first; a task nobody owns could not be cancelled.
      if (request.user.empty()) return {{"I am sorry I cannot schedule this task."}};
      Task task = request.task;
      task.owner_name = request.user;
      // An idle robot has no current task to wait for: "later" is now.
      const bool later = request.action == Intent::NewTaskLater && t0.current.has_value();
      task.window_start = later ? std::max(now, t0.current->planned_end) : now;
      task.window_end = task.window_start + options_.window;
      return trySchedule(std::move(task), later ? BookingMode::AfterCurrent : BookingMode::Now, request, t0);
    }
    case Intent::CancelTask: {
      if (!t0.current) return {{"I am not doing any task right now."}};
      const CancelResult result = agent_.cancelCurrent(t0.robot, request.user, request.pin);
      switch (result.status) {
        case CancelStatus::Cancelled: return {{"Task has been cancelled. Anything else I can do for you?"}, true};
        case CancelStatus::NeedPin:
          if (request.pin.empty()) return {.needs_pin = true};
          return {.say = {"Sorry, I cannot cancel the task for you."}, .identity_refused = true};
        case CancelStatus::NoTask: return {{"I am not doing any task right now."}};
        case CancelStatus::Unauthorized:
          return {.say = {"Sorry, I cannot cancel the task for you."}, .identity_refused = true};
        case CancelStatus::Failed: return {{"Sorry, I cannot cancel the task for you."}};
      }
      return {{"Sorry, I cannot cancel the task for you."}};
    }
    case Intent::Inquiry:
      if (!t0.current) return {{"I am free."}};
      return {{"I am on my way " + onMyWay(*t0.current, t0.carrying) + "."}};
    case Intent::ThanksGotIt: {
      const bool delivering =
          t0.current && t0.carrying &&
          (t0.current->type == TaskType::DeliverObject || t0.current->type == TaskType::MultiObjectDeliver);
      if (!delivering) return {{"You are welcome."}};
      const CompleteResult result = agent_.completeCarriedDelivery(t0.robot, request.user);
      switch (result.status) {
        case CompleteStatus::Completed: return {{"You are welcome. I have marked your delivery as done."}};
        case CompleteStatus::NotOwner: return {{"Sorry, this delivery is for someone else."}};
        case CompleteStatus::NothingCarried:
        case CompleteStatus::Failed: return {{"You are welcome."}};
      }
      return {{"You are welcome."}};
    }
    case Intent::Thanks: return {{"You are welcome."}};
    case Intent::Yes:
    case Intent::No:
    case Intent::Name:
    case Intent::Unknown: return {};
  }
  return {};
}

}  // namespace cobot::dialog
