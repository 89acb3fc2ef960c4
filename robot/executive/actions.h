// The task -> actions breakdown of the paper ("the CoBots execute tasks by breaking them into
// segments of actions such as navigate, ask, speak"): the ordered actions each of the five task
// types is made of.
//
//   GoToLocation        navigate(destination), ask(confirm)
//   DeliverObject       navigate(start), ask(load object), navigate(destination), ask(unload object)
//   DeliverMessage      navigate(destination), display(message), speak(message), ask(acknowledge)
//   Telepresence        navigate(destination), telepresence session (until the window ends or it is ended)
//   MultiObjectDeliver  for each stop, in the scheduled order: navigate(place), ask(load | unload object)
//
// A navigation to the place the previous action already is at is left out.
#pragma once

#include "common/task.h"

#include <string>
#include <string_view>
#include <vector>

namespace cobot::executive {

enum class ActionKind { Navigate, Ask, Speak, Display, Telepresence };
enum class AskKind { Confirm, Load, Unload, Acknowledge };

std::string_view toString(ActionKind kind);  // "navigate", "ask", "speak", "display", "telepresence"
std::string_view toString(AskKind kind);     // "confirm", "load", "unload", "acknowledge"

struct Action {
  ActionKind kind = ActionKind::Navigate;
  std::string place;  // where the action happens (Navigate: where to)
  AskKind ask = AskKind::Confirm;
  std::string object;  // Ask Load / Unload: the object put in or taken out
  std::string text;    // Speak, Display: the message; Ask: the question
  bool operator==(const Action&) const = default;
};

std::vector<Action> actionsFor(const Task& task);

// "navigate to 7405", "ask load 'stapler' at 7412", "speak at 7405", ...
std::string describe(const Action& action);

}  // namespace cobot::executive
