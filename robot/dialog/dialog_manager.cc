#include "robot/dialog/dialog_manager.h"

#include "robot/dialog/corpus.h"
#include "robot/dialog/text.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace cobot::dialog {
namespace {

constexpr std::string_view kAnythingElse = "Anything else I can do for you?";
constexpr std::string_view kHint =
    "Sorry, I did not understand. You can ask me what I am doing, give me a task, or cancel my task.";

std::string inQuotes(const std::string& phrase) { return "\u201C" + phrase + "\u201D"; }

std::string joinOr(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += i + 1 == items.size() ? " or " : ", ";
    out += items[i];
  }
  return out;
}

Question asking(Slot slot) {
  Question q;
  q.slot = slot;
  return q;
}

bool needsPlace(TaskType type) { return type != TaskType::MultiObjectDeliver; }

}  // namespace

std::string_view toString(DialogState state) {
  switch (state) {
    case DialogState::Idle: return "idle";
    case DialogState::Listening: return "listening";
    case DialogState::Understanding: return "understanding";
    case DialogState::Confirming: return "confirming";
    case DialogState::Choosing: return "choosing";
    case DialogState::Clarifying: return "clarifying";
    case DialogState::AskingSlot: return "asking";
    case DialogState::Acting: return "acting";
    case DialogState::Replying: return "replying";
    case DialogState::AnythingElse: return "anything_else";
    case DialogState::Ended: return "ended";
  }
  return "idle";
}

std::string_view toString(Slot slot) {
  switch (slot) {
    case Slot::None: return "none";
    case Slot::Destination: return "destination";
    case Slot::Start: return "start";
    case Slot::Object: return "object";
    case Slot::Recipient: return "recipient";
    case Slot::Message: return "message";
    case Slot::UserName: return "user_name";
    case Slot::Pin: return "pin";
    case Slot::PlaceOf: return "place_of";
    case Slot::Timing: return "timing";
    case Slot::Cancel: return "cancel";
  }
  return "none";
}

void DialogOptions::validate() const {
  auto require = [](bool ok, const char* field, const char* why) {
    if (!ok) throw std::invalid_argument(std::string("DialogOptions.") + field + ": " + why);
  };
  require(listen_timeout > 0, "listen_timeout", "must be positive");
  require(confirm_timeout > 0, "confirm_timeout", "must be positive");
  require(choose_timeout > 0, "choose_timeout", "must be positive");
  require(ask_timeout > 0, "ask_timeout", "must be positive");
  require(anything_else_timeout > 0, "anything_else_timeout", "must be positive");
  require(max_dialog > 0, "max_dialog", "must be positive");
  require(session_gap >= 0, "session_gap", "must not be negative");
  require(model_threshold >= 0 && model_threshold <= 1, "model_threshold", "must be in [0, 1]");
  require(clarify_below >= 0 && clarify_below <= 1, "clarify_below", "must be in [0, 1]");
  require(model_floor >= 0 && model_floor <= 1, "model_floor", "must be in [0, 1]");
  require(rest_after_cap >= 0, "rest_after_cap", "must not be negative");
  require(reprompts >= 0 && reprompts <= 5, "reprompts", "must be in [0, 5]");
  require(max_misunderstood >= 0 && max_misunderstood <= 10, "max_misunderstood", "must be in [0, 10]");
}

DialogManager::DialogManager(KnowledgeBase& kb, RequestHandler& handler, StatusSource status, DialogOptions options)
    : kb_(kb), handler_(handler), status_(std::move(status)), options_(options) {
  options_.validate();
  if (!status_) throw std::invalid_argument("DialogManager: no status source");
  lexicon_.person_words = kb_.personWords();
}

void DialogManager::useIntentModel(std::shared_ptr<const IntentModel> model) {
  model_ = std::move(model);
  classes_ = wordClassesOf(handler_.map());
}

Parse DialogManager::understand(const std::vector<Hypothesis>& nbest) {
  Parse p = parseBest(nbest, lexicon_);
  heard_.reset();
  // An answer to a question for a slot (a name, a message, an object, a PIN) is that value,
  // which the model, trained on requests, would read as one.
  if (!model_ || state_ == DialogState::AskingSlot || p.raw.empty()) return p;
  heard_ = model_->predict(intentFeatures(p.raw, classes_));
  const auto [intent, probability] = mostProbable(*heard_);
  if (!modelOverrides(p.intent, intent, probability, options_.model_threshold, options_.model_floor)) return p;
  if ((intent == Intent::NewTaskNow || intent == Intent::NewTaskLater) && !p.task.type) {
    const std::string phrase = slotPhrase(p);
    const Decision d = phrase.empty() ? Decision::Unknown : kb_.groundPlace(phrase).decision;
    if (d != Decision::Accept && d != Decision::Confirm) return p;  // no task the words make
    p.task.type = TaskType::GoToLocation;
    p.task.destination = phrase;
  }
  if (intent == Intent::Name && p.name.empty()) return p;
  p.intent = intent;
  return p;
}

TimeMs DialogManager::timeoutOf(DialogState state) const {
  switch (state) {
    case DialogState::Confirming:
    case DialogState::Clarifying: return options_.confirm_timeout;
    case DialogState::Choosing: return options_.choose_timeout;
    case DialogState::AskingSlot: return options_.ask_timeout;
    case DialogState::AnythingElse: return options_.anything_else_timeout;
    default: return options_.listen_timeout;
  }
}

void DialogManager::enter(DialogState state, DialogStep& step) {
  state_ = state;
  step.path.push_back(state);
  step.state = state;
  deadline_ = now_ + timeoutOf(state);
}

DialogStep DialogManager::begin(TimeMs now) {
  DialogStep step;
  const bool same_session = active() || (ended_at_ && now - *ended_at_ < options_.session_gap);
  now_ = std::max(now_, now);
  if (!same_session) started_ = now_;
  pending_.reset();
  last_request_.reset();
  user_.clear();
  pin_.clear();
  misunderstood_ = 0;
  return step;
}

DialogStep DialogManager::declineWhileResting() const {
  DialogStep step;
  step.say.push_back("Sorry, I have to finish my task first. Please ask me again in a few minutes.");
  step.state = state_;
  step.ended = true;
  return step;
}

void DialogManager::endAtCap(DialogStep& step) {
  end("I have to get back to my task now. Goodbye.", step);
  rest_until_ = now_ + options_.rest_after_cap;
}

DialogStep DialogManager::start(TimeMs now) {
  if (resting(now)) return declineWhileResting();
  DialogStep step = begin(now);
  if (now_ - started_ >= options_.max_dialog) {
    endAtCap(step);
    return step;
  }
  ask(DialogState::Listening, {}, "Hello, what can I do for you?", step);
  return step;
}

DialogStep DialogManager::hear(std::string_view text, TimeMs now) {
  return hear(std::vector<Hypothesis>{{std::string(text), 1.0}}, now);
}

DialogStep DialogManager::hear(const std::vector<Hypothesis>& nbest, TimeMs now) {
  DialogStep step;
  if (resting(now)) return declineWhileResting();
  if (!active()) {
    step = begin(now);
    enter(DialogState::Listening, step);
    reprompts_left_ = options_.reprompts;
    prompt_ = "What can I do for you?";
  }
  now_ = std::max(now_, now);
  if (now_ - started_ >= options_.max_dialog) {
    endAtCap(step);
    return step;
  }
  const Parse p = understand(nbest);
  if (!p.name.empty()) user_ = p.name;
  const DialogState waiting = state_;
  enter(DialogState::Understanding, step);
  state_ = waiting;  // understanding passes within this step; answers may stay where they were
  switch (waiting) {
    case DialogState::Confirming: answerConfirming(p, step); break;
    case DialogState::Clarifying: answerClarifying(p, step); break;
    case DialogState::Choosing: answerChoosing(p, step); break;
    case DialogState::AskingSlot: answerSlot(p, step); break;
    default: answerListening(p, step); break;
  }
  return step;
}

DialogStep DialogManager::tick(TimeMs now) {
  DialogStep step;
  step.state = state_;
  if (!active()) return step;
  now_ = std::max(now_, now);
  if (now_ - started_ >= options_.max_dialog) {
    endAtCap(step);
    return step;
  }
  if (now_ < deadline_) return step;
  if (reprompts_left_ <= 0) {
    end("Goodbye.", step);
    return step;
  }
  --reprompts_left_;
  step.say.push_back(prompt_);
  enter(state_, step);
  return step;
}

void DialogManager::ask(DialogState state, Question q, std::string text, DialogStep& step) {
  question_ = std::move(q);
  prompt_ = std::move(text);
  step.say.push_back(prompt_);
  reprompts_left_ = options_.reprompts;
  enter(state, step);
}

void DialogManager::misunderstood(std::string hint, DialogStep& step) {
  if (++misunderstood_ > options_.max_misunderstood) {
    end("Sorry, I cannot understand you. Goodbye.", step);
    return;
  }
  step.say.push_back(hint.empty() ? prompt_ : hint + " " + prompt_);
  enter(state_, step);
}

void DialogManager::end(std::string goodbye, DialogStep& step) {
  if (!goodbye.empty()) step.say.push_back(std::move(goodbye));
  pending_.reset();
  question_ = {};
  enter(DialogState::Ended, step);
  step.ended = true;
  ended_at_ = now_;
}

void DialogManager::anythingElse(DialogStep& step, bool already_asked) {
  pending_.reset();
  misunderstood_ = 0;
  if (already_asked) {
    question_ = {};
    prompt_ = std::string(kAnythingElse);
    reprompts_left_ = options_.reprompts;
    enter(DialogState::AnythingElse, step);
    return;
  }
  ask(DialogState::AnythingElse, {}, std::string(kAnythingElse), step);
}

bool DialogManager::isNewRequest(const Parse& p) const {
  switch (p.intent) {
    case Intent::Inquiry:
    case Intent::CancelTask:
    case Intent::ThanksGotIt: return true;
    case Intent::NewTaskNow:
    case Intent::NewTaskLater: return p.task.type.has_value() || last_request_.has_value();
    default: return false;
  }
}

void DialogManager::answerListening(const Parse& p, DialogStep& step) {
  if (isNewRequest(p)) {
    startRequest(p, step);
    return;
  }
  switch (p.intent) {
    case Intent::Name:
      misunderstood_ = 0;
      ask(DialogState::Listening, {}, "Nice to meet you, " + user_ + ". What can I do for you?", step);
      return;
    case Intent::Yes:
      misunderstood_ = 0;
      ask(DialogState::Listening, {}, "What can I do for you?", step);
      return;
    case Intent::No: end("Goodbye.", step); return;
    case Intent::Thanks: end("You are welcome. Goodbye.", step); return;
    default: misunderstood(std::string(kHint), step); return;
  }
}

void DialogManager::startRequest(const Parse& p, DialogStep& step) {
  misunderstood_ = 0;
  context_ = status_();
  Pending pending;
  pending.action = p.intent;
  pending.request = p.task;
  if ((p.intent == Intent::NewTaskLater || p.intent == Intent::NewTaskNow) && !p.task.type) {
    pending = *last_request_;  // "do it after your current task": the request before
    pending.action = p.intent;
  }
  pending_ = std::move(pending);
  if (clarify(p, step)) return;
  advance(step);
}

bool DialogManager::clarify(const Parse& p, DialogStep& step) {
  if (!heard_ || !context_.current) return false;
  const auto& pr = *heard_;
  const auto at = [&](Intent i) { return pr[static_cast<std::size_t>(i)]; };
  if (p.intent == Intent::NewTaskNow || p.intent == Intent::NewTaskLater) {
    const double both = at(Intent::NewTaskNow) + at(Intent::NewTaskLater);
    if (both <= 0 || at(p.intent) / both >= options_.clarify_below) return false;
    ask(DialogState::Clarifying, asking(Slot::Timing), "Do you want me to do that now, or after my current task?",
        step);
    return true;
  }
  if (p.intent == Intent::CancelTask && at(Intent::CancelTask) < options_.clarify_below) {
    ask(DialogState::Clarifying, asking(Slot::Cancel), "Should I cancel my current task?", step);
    return true;
  }
  return false;
}

void DialogManager::answerClarifying(const Parse& p, DialogStep& step) {
  if (!pending_) {
    answerListening(p, step);
    return;
  }
  if (question_.slot == Slot::Cancel) {
    if (p.intent == Intent::Yes || p.intent == Intent::CancelTask) return advance(step);
    if (p.intent == Intent::No) {
      step.say.push_back("OK, I will go on with it.");
      return anythingElse(step);
    }
    if (isNewRequest(p)) return startRequest(p, step);
    return misunderstood("", step);
  }
  // Timing: "now", "right away" or "after", "later", "when you are done" (said alone or as the
  // whole request again).
  const auto said = [&](std::initializer_list<std::string_view> words) {
    for (const auto& w : tokenize(p.raw))
      if (std::find(words.begin(), words.end(), w.text) != words.end()) return true;
    return false;
  };
  if (said({"after", "later", "afterwards", "done", "finish", "finished", "next"}) || p.intent == Intent::NewTaskLater)
    pending_->action = Intent::NewTaskLater;
  else if (said({"now", "immediately", "away", "first", "asap"}) || p.intent == Intent::NewTaskNow)
    pending_->action = Intent::NewTaskNow;
  else if (p.intent == Intent::No)
    return anythingElse(step);
  else
    return misunderstood("", step);
  advance(step);
}

DialogManager::PlaceSlot DialogManager::placeSlot(Slot role, std::string phrase, std::optional<std::size_t> leg) {
  PlaceSlot s;
  s.role = role;
  s.phrase = std::move(phrase);
  s.is_leg = leg.has_value();
  s.leg = leg.value_or(0);
  return s;
}

DialogManager::PlaceSlot* DialogManager::unresolved() {
  for (auto& s : pending_->places)
    if (s.id.empty()) return &s;
  return nullptr;
}

void DialogManager::advance(DialogStep& step) {
  Pending& pending = *pending_;
  const bool booking = pending.action == Intent::NewTaskNow || pending.action == Intent::NewTaskLater;
  if (booking) {
    TaskRequest& r = pending.request;
    const TaskType type = *r.type;
    if (type == TaskType::DeliverMessage && r.recipient.empty()) {
      ask(DialogState::AskingSlot, asking(Slot::Recipient), "Who is the message for?", step);
      return;
    }
    if (type == TaskType::DeliverMessage && r.message.empty()) {
      ask(DialogState::AskingSlot, asking(Slot::Message), "What is the message?", step);
      return;
    }
    if (type == TaskType::DeliverObject && !r.escort && r.object.empty() && r.start != kHere) {
      ask(DialogState::AskingSlot, asking(Slot::Object), "What should I bring?", step);
      return;
    }
    if (needsPlace(type) && r.destination.empty()) {
      const std::string q = type == TaskType::DeliverObject && !r.escort ? "Where should I bring it?"
                            : type == TaskType::Telepresence             ? "Which room should I go to for telepresence?"
                                                                         : "Where would you like me to go?";
      ask(DialogState::AskingSlot, asking(Slot::Destination), q, step);
      return;
    }
    if (!pending.places_listed) {
      pending.places_listed = true;
      if (type == TaskType::DeliverMessage)
        pending.places.push_back(placeSlot(Slot::Recipient, r.recipient));
      else if (needsPlace(type))
        pending.places.push_back(placeSlot(Slot::Destination, r.destination));
      if (type == TaskType::DeliverObject || type == TaskType::MultiObjectDeliver)
        pending.places.push_back(placeSlot(Slot::Start, r.start.empty() ? std::string(kHere) : r.start));
      for (std::size_t i = 0; i < r.legs.size(); ++i)
        pending.places.push_back(placeSlot(Slot::Destination, r.legs[i].place, i));
    }
    while (PlaceSlot* slot = unresolved()) {
      if (slot->phrase == kHere) {
        if (context_.here.empty()) {
          step.say.push_back("Sorry, I do not know where I am right now, so I cannot do that.");
          anythingElse(step);
          return;
        }
        slot->id = context_.here;
        continue;
      }
      groundNext(*slot, step);
      if (!slot->id.empty()) continue;
      return;  // a question is pending
    }
  }
  // A booking is owned by who asked (so that they may cancel it later); a cancel and a receipt
  // say who asks.
  const bool needs_name =
      booking || (context_.current && (pending.action == Intent::CancelTask ||
                                       (pending.action == Intent::ThanksGotIt && context_.carrying)));
  if (needs_name && user_.empty()) {
    ask(DialogState::AskingSlot, asking(Slot::UserName), "May I have your name?", step);
    return;
  }
  act(step);
}

std::string DialogManager::confirmText(const PlaceSlot& slot, const std::string& id,
                                       const std::string& via_person) const {
  const std::string place = handler_.spokenPlace(id, slot.phrase);
  if (slot.role == Slot::Recipient)
    return "The message is for " + (via_person.empty() ? inQuotes(slot.phrase) : via_person) + ", " +
           placeLabel(handler_.map(), id) + ", is that correct?";
  if (slot.role == Slot::Start) return "I will pick it up at " + place + ", is that correct?";
  if (slot.is_leg)
    return "I am taking the " + pending_->request.legs[slot.leg].object + " to " + place + ", is that correct?";
  return "I am going to " + place + ", is that correct?";
}

void DialogManager::groundNext(PlaceSlot& slot, DialogStep& step) {
  const Grounding g = kb_.groundPlace(slot.phrase);
  std::vector<std::string> ids;
  for (const auto& c : g.candidates)
    if (std::find(slot.rejected.begin(), slot.rejected.end(), c.target) == slot.rejected.end()) ids.push_back(c.target);
  switch (g.decision) {
    case Decision::Accept: slot.id = g.best()->target; return;
    case Decision::Confirm:
      ask(DialogState::Confirming, {slot.role, slot.phrase, {g.best()->target}},
          confirmText(slot, g.best()->target, g.best()->via_person), step);
      return;
    case Decision::Choose: offer(slot, ids, step); return;
    case Decision::Unknown: askPlaceOf(slot, step); return;
  }
}

void DialogManager::offer(PlaceSlot& slot, std::vector<std::string> ids, DialogStep& step) {
  if (ids.empty()) {
    askPlaceOf(slot, step);
    return;
  }
  std::vector<std::string> labels;
  for (const auto& id : ids) labels.push_back(placeLabel(handler_.map(), id));
  ask(DialogState::Choosing, {slot.role, slot.phrase, ids},
      "I am not sure where " + inQuotes(slot.phrase) + " is. Do you mean " + joinOr(labels) +
          (ids.size() == 1 ? "?" : "? Please say which one, or none of them."),
      step);
}

void DialogManager::askPlaceOf(PlaceSlot& slot, DialogStep& step) {
  ask(DialogState::AskingSlot, Question{Slot::PlaceOf, slot.phrase, {}},
      "I do not know where " + inQuotes(slot.phrase) + " is. Please tell me the room number or the name of the place.",
      step);
}

void DialogManager::resolve(PlaceSlot& slot, const std::string& id, DialogStep& step) {
  kb_.confirm(RelationKind::PlaceName, slot.phrase, id);
  slot.id = id;
  misunderstood_ = 0;
  advance(step);
}

DialogManager::PlaceSlot* DialogManager::placeInQuestion(const Parse& p, DialogStep& step) {
  PlaceSlot* slot = pending_ ? unresolved() : nullptr;
  if (!slot) {
    answerListening(p, step);
    return nullptr;
  }
  if (isNewRequest(p)) {
    startRequest(p, step);
    return nullptr;
  }
  return slot;
}

void DialogManager::answerConfirming(const Parse& p, DialogStep& step) {
  PlaceSlot* slot = placeInQuestion(p, step);
  if (!slot) return;
  const std::string proposed = question_.options.empty() ? std::string() : question_.options.front();
  if (p.intent == Intent::Yes) {
    resolve(*slot, proposed, step);
    return;
  }
  if (p.intent == Intent::No) {
    kb_.reject(RelationKind::PlaceName, slot->phrase, proposed);
    slot->rejected.push_back(proposed);
    std::vector<std::string> rest;
    for (const auto& c : kb_.groundPlace(slot->phrase).candidates)
      if (std::find(slot->rejected.begin(), slot->rejected.end(), c.target) == slot->rejected.end())
        rest.push_back(c.target);
    offer(*slot, rest, step);
    return;
  }
  misunderstood("Please say yes or no.", step);
}

void DialogManager::answerChoosing(const Parse& p, DialogStep& step) {
  PlaceSlot* slot = placeInQuestion(p, step);
  if (!slot) return;
  const auto& ids = question_.options;
  if (auto k = parseChoice(p.text, ids.size())) {
    resolve(*slot, ids[*k], step);
    return;
  }
  if (p.intent == Intent::Yes && ids.size() == 1) {
    resolve(*slot, ids.front(), step);
    return;
  }
  if (p.intent == Intent::No) {
    for (const auto& id : ids) slot->rejected.push_back(id);
    askPlaceOf(*slot, step);
    return;
  }
  const Grounding g = kb_.groundPlace(slotPhrase(p));
  for (const auto& c : g.candidates)
    if (std::find(ids.begin(), ids.end(), c.target) != ids.end() || g.decision == Decision::Accept) {
      resolve(*slot, c.target, step);
      return;
    }
  misunderstood("Sorry, which one?", step);
}

void DialogManager::answerSlot(const Parse& p, DialogStep& step) {
  if (!pending_) {
    answerListening(p, step);
    return;
  }
  // A new task is heard as the answer to a slot question ("go to the kitchen" for "where?"),
  // unless the question was for a name, a PIN or where an unknown place is.
  const bool task = p.intent == Intent::NewTaskNow || p.intent == Intent::NewTaskLater;
  if (isNewRequest(p) &&
      (!task || question_.slot == Slot::UserName || question_.slot == Slot::Pin || question_.slot == Slot::PlaceOf)) {
    startRequest(p, step);
    return;
  }
  if (p.intent == Intent::No && question_.slot != Slot::Message) {
    step.say.push_back("OK.");
    anythingElse(step);
    return;
  }
  TaskRequest& r = pending_->request;
  switch (question_.slot) {
    case Slot::UserName: {
      std::string name = p.name;
      const auto words = tokenize(p.raw);
      if (name.empty() && p.intent == Intent::Unknown && !words.empty() && words.size() <= 3) name = p.raw;
      if (name.empty()) {
        misunderstood("", step);
        return;
      }
      user_ = capUtf8(name, 64);
      advance(step);
      return;
    }
    case Slot::Pin: {
      const std::string digits = spokenDigits(p.raw);
      if (digits.empty()) {
        misunderstood("Please say the digits of your PIN.", step);
        return;
      }
      pin_ = digits.substr(0, 16);
      advance(step);
      return;
    }
    case Slot::PlaceOf: {
      PlaceSlot* slot = unresolved();
      const Grounding g = kb_.groundPlace(slotPhrase(p));
      if (slot && (g.decision == Decision::Accept || g.decision == Decision::Confirm)) {
        resolve(*slot, g.best()->target, step);
        return;
      }
      misunderstood("Sorry, I do not know that place either.", step);
      return;
    }
    case Slot::Destination:
    case Slot::Recipient: {
      std::string phrase =
          question_.slot == Slot::Recipient && !p.task.recipient.empty() ? p.task.recipient : slotPhrase(p);
      if (phrase.empty()) {
        misunderstood("", step);
        return;
      }
      (question_.slot == Slot::Recipient ? r.recipient : r.destination) = phrase;
      advance(step);
      return;
    }
    case Slot::Object: {
      std::string object = objectPhrase(p);
      if (object.empty()) {
        misunderstood("", step);
        return;
      }
      r.object = object;
      advance(step);
      return;
    }
    case Slot::Message:
      if (p.raw.empty()) {
        misunderstood("", step);
        return;
      }
      r.message = p.raw;
      advance(step);
      return;
    case Slot::Start:
    case Slot::None: misunderstood("", step); return;
  }
}

void DialogManager::act(DialogStep& step) {
  Pending& pending = *pending_;
  GroundedRequest g;
  g.action = pending.action;
  g.user = user_;
  g.pin = std::exchange(pin_, {});
  if (pending.request.type) {
    const TaskRequest& r = pending.request;
    Task& t = g.task;
    t.type = *r.type;
    for (const auto& s : pending.places) {
      if (s.is_leg) continue;
      if (s.role == Slot::Start) {
        t.start_location = s.id;
        g.start_phrase = s.phrase;
      } else {
        t.destination = s.id;
        g.destination_phrase = s.phrase;
      }
    }
    if (t.type == TaskType::DeliverObject)
      t.object = r.escort ? std::string(kEscortObject) : r.object.empty() ? std::string(kHandedObject) : r.object;
    if (t.type == TaskType::DeliverMessage) t.message = r.message;
    if (t.type == TaskType::MultiObjectDeliver) {
      for (const auto& leg : r.legs) t.stops.push_back({t.start_location, StopAction::Pickup, leg.object});
      for (const auto& s : pending.places)
        if (s.is_leg) t.stops.push_back({s.id, StopAction::Dropoff, r.legs[s.leg].object});
      t.start_location.clear();
    }
  }
  enter(DialogState::Acting, step);
  context_ = status_();
  const Reply reply = handler_.handle(g, context_, now_);
  if (reply.needs_pin) {
    ask(DialogState::AskingSlot, asking(Slot::Pin), "Please tell me your PIN.", step);
    return;
  }
  // A name (or PIN) a cancel was refused for is not tried again: the next cancel asks.
  if (reply.identity_refused) user_.clear();
  if (g.action == Intent::NewTaskNow || g.action == Intent::NewTaskLater) last_request_ = pending;
  enter(DialogState::Replying, step);
  step.say.insert(step.say.end(), reply.say.begin(), reply.say.end());
  anythingElse(step, reply.asked_anything_else);
}

}  // namespace cobot::dialog
