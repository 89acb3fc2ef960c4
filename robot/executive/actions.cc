#include "robot/executive/actions.h"

namespace cobot::executive {

std::string_view toString(ActionKind kind) {
  switch (kind) {
    case ActionKind::Navigate: return "navigate";
    case ActionKind::Ask: return "ask";
    case ActionKind::Speak: return "speak";
    case ActionKind::Display: return "display";
    case ActionKind::Telepresence: return "telepresence";
  }
  return "unknown";
}

std::string_view toString(AskKind kind) {
  switch (kind) {
    case AskKind::Confirm: return "confirm";
    case AskKind::Load: return "load";
    case AskKind::Unload: return "unload";
    case AskKind::Acknowledge: return "acknowledge";
  }
  return "unknown";
}

namespace {

class Builder {
 public:
  void navigate(const std::string& place) {
    if (place == here_) return;
    actions_.push_back({ActionKind::Navigate, place, AskKind::Confirm, "", ""});
    here_ = place;
  }
  void ask(AskKind kind, const std::string& object, std::string question) {
    actions_.push_back({ActionKind::Ask, here_, kind, object, std::move(question)});
  }
  void add(ActionKind kind, std::string text) {
    actions_.push_back({kind, here_, AskKind::Confirm, "", std::move(text)});
  }
  std::vector<Action> take() { return std::move(actions_); }

 private:
  std::vector<Action> actions_;
  std::string here_;
};

std::string loadQuestion(const std::string& object) {
  return "Please put the " + object + " in my basket and tell me when you are done.";
}

std::string unloadQuestion(const std::string& object) {
  return "I have brought the " + object + ". Please take it and tell me when you are done.";
}

}  // namespace

std::vector<Action> actionsFor(const Task& task) {
  Builder b;
  switch (task.type) {
    case TaskType::GoToLocation:
      b.navigate(task.destination);
      b.ask(AskKind::Confirm, "", "I have arrived. Is this where you wanted me to be?");
      break;
    case TaskType::DeliverObject:
      b.navigate(task.start_location);
      b.ask(AskKind::Load, task.object, loadQuestion(task.object));
      b.navigate(task.destination);
      b.ask(AskKind::Unload, task.object, unloadQuestion(task.object));
      break;
    case TaskType::DeliverMessage: {
      const std::string from = task.owner_name.empty() ? "" : " from " + task.owner_name;
      b.navigate(task.destination);
      b.add(ActionKind::Display, task.message);
      b.add(ActionKind::Speak, "I have a message" + from + ": " + task.message);
      b.ask(AskKind::Acknowledge, "", "Please tell me that you got the message.");
      break;
    }
    case TaskType::Telepresence:
      b.navigate(task.destination);
      b.add(ActionKind::Telepresence, "Starting the telepresence session.");
      break;
    case TaskType::MultiObjectDeliver:
      for (const auto& stop : task.stops) {
        b.navigate(stop.place);
        if (stop.action == StopAction::Pickup)
          b.ask(AskKind::Load, stop.object, loadQuestion(stop.object));
        else
          b.ask(AskKind::Unload, stop.object, unloadQuestion(stop.object));
      }
      break;
  }
  return b.take();
}

std::string describe(const Action& action) {
  switch (action.kind) {
    case ActionKind::Navigate: return "navigate to " + action.place;
    case ActionKind::Ask:
      return "ask " + std::string(toString(action.ask)) + (action.object.empty() ? "" : " '" + action.object + "'") +
             " at " + action.place;
    default: return std::string(toString(action.kind)) + " at " + action.place;
  }
}

}  // namespace cobot::executive
