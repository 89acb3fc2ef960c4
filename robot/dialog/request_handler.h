// The interrupt handler's request handling: the paper's Algorithm 1 (RequestHandler) and
// Algorithm 2 (TrySchedule), with the paper's spoken replies, over a SchedulingAgent seam that
// this core owns. The real agent talks to cobot-server over DDS; tests use an in-memory fake.
//
//   NEW_TASK_NOW    T.start = now;            TrySchedule(T, now)   (owned by the speaker; no name: refused)
//   NEW_TASK_LATER  T.start = T0.planned_end; TrySchedule(T, after current)   (idle: as now)
//   TrySchedule     success: TaskToSpeech(T) + "."  /  + " after I finish my current task."
//                   failure: "I am sorry I cannot schedule this task."
//   CANCEL_TASK     the server decides (its dialog policy: the owner's or an administrator's
//                   name, a PIN, or not at all) and mails the owner:
//                   "Task has been cancelled. Anything else I can do for you?"
//                   / "Sorry, I cannot cancel the task for you."
//                   When the server wants a PIN the reply asks the dialog for one (needs_pin).
//   INQUIRY         "I am on my way " + where T0 takes the robot, or "I am free."
//   THANKS_GOT_IT   from the owner of the delivery on board: completes it on the spot.
#pragma once

#include "common/map.h"
#include "common/task.h"
#include "common/time.h"
#include "robot/dialog/parser.h"

#include <optional>
#include <string>
#include <vector>

namespace cobot::dialog {

enum class BookingMode { Now, AfterCurrent };

struct BookResult {
  bool success = false;
  std::string reason;  // why not, for logs (the robot says the paper's sentence)
  TaskId task_id = 0;
};

enum class CancelStatus { Cancelled, Unauthorized, NeedPin, NoTask, Failed };
struct CancelResult {
  CancelStatus status = CancelStatus::Failed;
  std::string reason;
};

enum class CompleteStatus { Completed, NotOwner, NothingCarried, Failed };
struct CompleteResult {
  CompleteStatus status = CompleteStatus::Failed;
  std::string reason;
};

// The scheduling agent as the robot sees it. Calls block until the server answered (or the
// implementation gave up and returned a failure).
class SchedulingAgent {
 public:
  virtual ~SchedulingAgent() = default;
  virtual BookResult book(const Task& task, BookingMode mode, const std::string& robot) = 0;
  // Cancels the robot's current task on behalf of `requester`, with the PIN they said (may be
  // empty): NeedPin when the server's policy wants one and none was given.
  virtual CancelResult cancelCurrent(const std::string& robot, const std::string& requester,
                                     const std::string& pin) = 0;
  // `requester` says they received the object the robot carries.
  virtual CompleteResult completeCarriedDelivery(const std::string& robot, const std::string& requester) = 0;
};

// GetTaskStatus() of the paper: what the robot is doing when it is interrupted.
struct RobotContext {
  std::string robot;
  std::optional<Task> current;  // T0 (type, places, owner, object, planned_end)
  bool carrying = false;        // T0's object is on board
  std::string here;             // id of the place the robot is at or nearest to
};

// A task request whose places are grounded to map ids, with the words the user used for them
// (so the robot can say "“the meeting room”, Room 7405").
struct GroundedRequest {
  Intent action = Intent::Unknown;
  Task task;                       // type, destination, start_location, object, message, stops
  std::string destination_phrase;  // as said; empty when the robot chose the place itself
  std::string start_phrase;
  std::string user;  // the speaker's name, empty when unknown
  std::string pin;   // CANCEL_TASK: the PIN the speaker said, empty when none
};

struct HandlerOptions {
  TimeMs window = 30 * kMinuteMs;  // a dialog task must be done this long after its start
};

struct Reply {
  std::vector<std::string> say;
  bool asked_anything_else = false;  // the reply already ends with "Anything else I can do for you?"
  bool needs_pin = false;            // CANCEL_TASK: ask the speaker for their PIN and try again
  bool identity_refused = false;     // CANCEL_TASK: not for who the speaker said they are (or their PIN)
};

// The object of an escort (a DeliverObject whose object is the person walking along).
inline constexpr std::string_view kEscortObject = "visitor";
// The object of "bring this": the speaker hands it over.
inline constexpr std::string_view kHandedObject = "item";

class RequestHandler {
 public:
  // `map` and `agent` must outlive the handler.
  RequestHandler(SchedulingAgent& agent, const Map& map, HandlerOptions options = {});

  // Algorithm 1, one iteration: `t0` is GetTaskStatus(), `request` the parser's (action, args).
  Reply handle(const GroundedRequest& request, const RobotContext& t0, TimeMs now);

  // "Going to “the meeting room”, Room 7405" (no final period): the user's phrase in the
  // paper's quotes, then the place, when the phrase is not simply the place's own label.
  std::string taskToSpeech(const Task& task, const std::string& destination_phrase = {},
                           const std::string& start_phrase = {}) const;
  const Map& map() const { return map_; }
  // A place as the robot says it: "“the meeting room”, Room 7405", or "Room 7405" when the
  // phrase is empty, kHere, or the place's own label or id.
  std::string spokenPlace(const std::string& id, const std::string& phrase) const;
  // Where T0 takes the robot, after "I am on my way ": "to Room 7405".
  std::string onMyWay(const Task& task, bool carrying) const;

 private:
  Reply trySchedule(Task task, BookingMode mode, const GroundedRequest& request, const RobotContext& t0);

  SchedulingAgent& agent_;
  const Map& map_;
  HandlerOptions options_;
};

}  // namespace cobot::dialog
