// The dialog FSM of the paper's interrupt handler: a passer-by presses "Speak" and the robot
// listens, understands (parser), grounds the places (knowledge base), confirms a grounding it
// is unsure of, offers candidates when it is very unsure, asks for a missing slot (destination,
// object, recipient, message, the user's name for a cancel, their PIN when the server asks for
// one), acts (RequestHandler: the paper's
// Algorithms 1 and 2), replies, asks "Anything else I can do for you?" and ends.
//
//   Idle -start/hear-> Listening -hear-> Understanding -> { Confirming | Choosing | AskingSlot }*
//        -> Acting -> Replying -> AnythingElse -hear-> Understanding ... | -no/thanks/timeout-> Ended
//
// Understanding, Acting and Replying are passed through within one step; every state a step can
// end in waits with a timeout: when it expires the robot asks once more (`reprompts`), then
// says goodbye and ends. Unusable answers in a row (`max_misunderstood`) and the whole dialog's
// length (`max_dialog`) are capped too, and a new request (an inquiry, a task, a cancel) is
// always heard, whatever question is pending: no input can leave the dialog stuck.
//
// Nor can dialogs keep the robot from its task: the length cap counts from the start of a
// session, and a press of "Speak" during a dialog (which starts it over) or a dialog begun less
// than `session_gap` after the last one ended belongs to the same session. A session that
// reaches the cap ends ("I have to get back to my task now."), and for `rest_after_cap` after it
// the robot starts no dialog (it says once per press that it must finish its task first). How
// often a press is taken at all is the robot's SpeakGate (speak_gate.h).
// Time is passed in; nothing here reads a clock. Each step returns the robot's utterances.
#pragma once

#include "common/time.h"
#include "robot/dialog/intent_model.h"
#include "robot/dialog/knowledge_base.h"
#include "robot/dialog/parser.h"
#include "robot/dialog/request_handler.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cobot::dialog {

enum class DialogState {
  Idle,
  Listening,
  Understanding,
  Confirming,
  Choosing,
  Clarifying,
  AskingSlot,
  Acting,
  Replying,
  AnythingElse,
  Ended,
};
std::string_view toString(DialogState state);  // "listening", ...

// What is asked: a slot of the request (AskingSlot), or what the request is (Clarifying: Timing,
// "now, or after my current task?"; Cancel, "should I cancel my current task?").
enum class Slot { None, Destination, Start, Object, Recipient, Message, UserName, Pin, PlaceOf, Timing, Cancel };
std::string_view toString(Slot slot);

struct DialogOptions {
  TimeMs listen_timeout = 20 * kSecondMs;         // Listening: nobody speaks
  TimeMs confirm_timeout = 15 * kSecondMs;        // Confirming: no yes or no
  TimeMs choose_timeout = 15 * kSecondMs;         // Choosing: no choice
  TimeMs ask_timeout = 15 * kSecondMs;            // AskingSlot: no answer
  TimeMs anything_else_timeout = 10 * kSecondMs;  // AnythingElse: no answer
  TimeMs max_dialog = 5 * kMinuteMs;              // the whole dialog session
  TimeMs session_gap = 30 * kSecondMs;            // a dialog begun sooner after one ends continues its session
  TimeMs rest_after_cap = 5 * kMinuteMs;          // no dialog for this long after a session reached the cap
  int reprompts = 1;                              // times a silent user is asked again before the dialog ends
  int max_misunderstood = 2;                      // unusable answers in a row that are tolerated
  // With an intent model (useIntentModel): its intent replaces the grammar's when the model is
  // at least this sure of another one, or when the grammar found none and the model is at least
  // model_floor sure (below it the words stay not understood).
  double model_threshold = 0.9;
  double model_floor = 0.5;
  // With an intent model: a task said while the robot has one, of which the model is less sure
  // than this that it is for now (or for later) against the other, is asked about ("now, or
  // after my current task?"); so is a cancel the model is less sure of than this.
  double clarify_below = 0.75;
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct DialogStep {
  std::vector<std::string> say;           // what the robot says, in order
  DialogState state = DialogState::Idle;  // where the dialog rests after this step
  bool ended = false;                     // the dialog ended in this step: back to the schedule
  std::vector<DialogState> path;          // states passed through in this step, in order
};

// What the robot waits for, for user interfaces and simulated users.
struct Question {
  Slot slot = Slot::None;            // the slot asked or being grounded
  std::string phrase;                // the phrase being grounded (Confirming, Choosing, PlaceOf)
  std::vector<std::string> options;  // Confirming: the proposed place id; Choosing: the offered ids
};

class DialogManager {
 public:
  using StatusSource = std::function<RobotContext()>;  // GetTaskStatus()
  // All references must outlive the manager.
  DialogManager(KnowledgeBase& kb, RequestHandler& handler, StatusSource status, DialogOptions options = {});
  // Understands intents with `model` as well as with the grammar (DialogOptions::model_threshold);
  // without one, with the grammar alone.
  void useIntentModel(std::shared_ptr<const IntentModel> model);

  // The "Speak" button: greet and listen (starts over if a dialog is going on, in the same
  // session). While the robot rests after a capped session, it only says it must go on.
  DialogStep start(TimeMs now);
  // One utterance; outside a dialog it starts one. The n-best form picks the hypothesis that
  // parses best (recognizer confidence x parse completeness).
  DialogStep hear(std::string_view text, TimeMs now);
  DialogStep hear(const std::vector<Hypothesis>& nbest, TimeMs now);
  // Lets time pass: timeouts, reprompts, the dialog's length cap.
  DialogStep tick(TimeMs now);

  DialogState state() const { return state_; }
  bool active() const { return state_ != DialogState::Idle && state_ != DialogState::Ended; }
  const Question& question() const { return question_; }
  const std::string& user() const { return user_; }  // the speaker's name, once said

 private:
  struct PlaceSlot {
    Slot role = Slot::Destination;  // Destination, Start or Recipient (legs are Destination)
    std::string phrase;
    std::string id;       // grounded place id; empty while unresolved
    std::size_t leg = 0;  // MultiObjectDeliver: the leg this is the place of
    bool is_leg = false;
    std::vector<std::string> rejected;
  };
  struct Pending {
    Intent action = Intent::Unknown;
    TaskRequest request;
    std::vector<PlaceSlot> places;
    bool places_listed = false;
  };

  // The grammar's parse of the best hypothesis, its intent judged with the model's (not for an
  // answer to a slot question): a task the model hears where the grammar found none is taken
  // when its words name a place (a bare "seventy four twelve" is a trip there).
  // Sets heard_ to the model's probabilities (none without a model or for a slot answer).
  Parse understand(const std::vector<Hypothesis>& nbest);
  // Asks what the request `p` is when the model is unsure of it (DialogOptions::clarify_below).
  bool clarify(const Parse& p, DialogStep& step);
  void answerClarifying(const Parse& p, DialogStep& step);
  DialogStep begin(TimeMs now);
  bool resting(TimeMs now) const { return !active() && now < rest_until_; }
  DialogStep declineWhileResting() const;
  void endAtCap(DialogStep& step);
  bool isNewRequest(const Parse& p) const;
  void startRequest(const Parse& p, DialogStep& step);
  void advance(DialogStep& step);
  void groundNext(PlaceSlot& slot, DialogStep& step);
  void act(DialogStep& step);
  void answerListening(const Parse& p, DialogStep& step);
  void answerConfirming(const Parse& p, DialogStep& step);
  void answerChoosing(const Parse& p, DialogStep& step);
  void answerSlot(const Parse& p, DialogStep& step);
  void resolve(PlaceSlot& slot, const std::string& id, DialogStep& step);
  void offer(PlaceSlot& slot, std::vector<std::string> ids, DialogStep& step);
  void askPlaceOf(PlaceSlot& slot, DialogStep& step);
  void ask(DialogState state, Question q, std::string text, DialogStep& step);
  void misunderstood(std::string hint, DialogStep& step);
  void anythingElse(DialogStep& step, bool already_asked = false);
  void end(std::string goodbye, DialogStep& step);
  void enter(DialogState state, DialogStep& step);
  PlaceSlot* unresolved();
  // The place a confirmation or choice is about; nullptr when the answer was taken as
  // something else (no request pending, or a new request), which it has then handled.
  PlaceSlot* placeInQuestion(const Parse& p, DialogStep& step);
  static PlaceSlot placeSlot(Slot role, std::string phrase, std::optional<std::size_t> leg = std::nullopt);
  std::string confirmText(const PlaceSlot& slot, const std::string& id, const std::string& via_person) const;
  TimeMs timeoutOf(DialogState state) const;

  KnowledgeBase& kb_;
  RequestHandler& handler_;
  StatusSource status_;
  DialogOptions options_;
  Lexicon lexicon_;
  std::shared_ptr<const IntentModel> model_;
  WordClasses classes_;                       // of the map, for the model
  std::optional<IntentProbabilities> heard_;  // the model's, for the utterance being understood

  DialogState state_ = DialogState::Idle;
  Question question_;
  std::string prompt_;  // the last question, repeated on a timeout
  std::string user_;
  std::string pin_;  // said for the cancel being tried; forgotten once it was tried
  std::optional<Pending> pending_;
  std::optional<Pending> last_request_;  // for "do it after your current task"
  RobotContext context_;
  TimeMs now_ = 0;
  TimeMs started_ = 0;  // the session's start
  std::optional<TimeMs> ended_at_;
  TimeMs rest_until_ = 0;
  TimeMs deadline_ = 0;
  int reprompts_left_ = 0;
  int misunderstood_ = 0;
};

}  // namespace cobot::dialog
