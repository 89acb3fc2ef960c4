// A small synthetic floor, a fake scheduling agent and a dialog wired to them, for the tests.
#pragma once

#include "robot/dialog/dialog_manager.h"

#include <algorithm>
#include <string>
#include <vector>

namespace cobot::dialog::testing {

inline Place place(std::string id, std::string name, PlaceKind kind, std::vector<std::string> aliases = {},
                   std::string occupant = {}) {
  Place p;
  p.id = std::move(id);
  p.name = std::move(name);
  p.kind = kind;
  p.aliases = std::move(aliases);
  p.occupant = std::move(occupant);
  return p;
}

inline Map testMap() {
  return Map("test floor", {},
             {place("7401", "Office 7401", PlaceKind::Office, {}, "Manuela Veloso"),
              place("7402", "Office 7402", PlaceKind::Office, {}, "Brian Coltin"),
              place("7404", "Kitchen 7404", PlaceKind::Kitchen, {"the kitchen"}),
              place("7405", "Meeting room 7405", PlaceKind::MeetingRoom, {"the meeting room"}),
              place("7410", "Meeting room 7410", PlaceKind::MeetingRoom, {"the small meeting room"}),
              place("7412", "Office 7412", PlaceKind::Office, {}, "Adam Smith"),
              place("7420", "Storage 7420", PlaceKind::Storage, {"the supply closet"}),
              place("elevator", "Elevator", PlaceKind::Elevator, {"the lift"})});
}

// The server as a test needs it: books anything unless "now" while an object is on board,
// cancels for the owner or an administrator, completes a carried delivery for its owner.
class FakeAgent final : public SchedulingAgent {
 public:
  struct Booking {
    Task task;
    BookingMode mode;
    std::string robot;
  };
  RobotContext robot{"cobot1", std::nullopt, false, "7420"};
  std::vector<std::string> admins{"Admin"};
  std::vector<Booking> bookings;
  std::vector<std::string> cancel_requests;
  std::vector<std::string> completions;
  bool refuse_all = false;

  BookResult book(const Task& task, BookingMode mode, const std::string& robot_id) override {
    if (refuse_all || (mode == BookingMode::Now && robot.carrying)) return {false, "robot is carrying an object", 0};
    bookings.push_back({task, mode, robot_id});
    return {true, "", static_cast<TaskId>(bookings.size())};
  }
  // Non-empty: the server's dialog policy is "pin" and this is the owner's PIN.
  std::string owner_pin;
  std::vector<std::string> cancel_pins;
  CancelResult cancelCurrent(const std::string& robot_id, const std::string& requester,
                             const std::string& pin) override {
    cancel_requests.push_back(requester);
    cancel_pins.push_back(pin);
    if (!robot.current) return {CancelStatus::NoTask, "no current task"};
    if (!owner_pin.empty()) {
      if (pin.empty()) return {CancelStatus::NeedPin, "a PIN is needed"};
      if (pin != owner_pin) return {CancelStatus::Unauthorized, "wrong PIN"};
      robot.current.reset();
      return {CancelStatus::Cancelled, ""};
    }
    const bool admin = std::find(admins.begin(), admins.end(), requester) != admins.end();
    if (requester != robot.current->owner_name && !admin) return {CancelStatus::Unauthorized, "not the owner"};
    robot.current.reset();
    return {CancelStatus::Cancelled, ""};
  }
  CompleteResult completeCarriedDelivery(const std::string& robot_id, const std::string& requester) override {
    completions.push_back(requester);
    if (!robot.current || !robot.carrying) return {CompleteStatus::NothingCarried, ""};
    if (robot.current->owner_name != requester) return {CompleteStatus::NotOwner, ""};
    robot.current.reset();
    robot.carrying = false;
    return {CompleteStatus::Completed, ""};
  }
};

inline Task goTo(std::string destination, std::string owner, TimeMs planned_end) {
  Task t;
  t.id = 77;
  t.type = TaskType::GoToLocation;
  t.destination = std::move(destination);
  t.owner_name = std::move(owner);
  t.planned_end = planned_end;
  return t;
}

// Map, knowledge base, handler and dialog, in the order they depend on each other.
struct World {
  explicit World(DialogOptions options = {}) : World(KnowledgeBase(map_holder()), options) {}
  World(KnowledgeBase knowledge, DialogOptions options)
      : kb(std::move(knowledge)),
        handler(agent, map_holder()),
        dialog(
            kb, handler, [this] { return agent.robot; }, options) {}

  static const Map& map_holder() {
    static const Map map = testMap();
    return map;
  }
  const Map& map() const { return map_holder(); }
  // Presses Speak and says who speaks, as a test whose bookings are not about names begins: the
  // robot asks a booker's name when it does not know it.
  void meet(TimeMs now, const std::string& name = "Alex") {
    dialog.start(now);
    dialog.hear("my name is " + name, now);
  }

  FakeAgent agent;
  KnowledgeBase kb;
  RequestHandler handler;
  DialogManager dialog;
};

}  // namespace cobot::dialog::testing
