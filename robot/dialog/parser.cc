#include "robot/dialog/parser.h"

#include "robot/dialog/text.h"

#include <algorithm>
#include <array>
#include <initializer_list>

namespace cobot::dialog {
namespace {

using Words = std::vector<Word>;
using List = std::initializer_list<std::string_view>;

bool in(std::string_view w, List set) { return std::find(set.begin(), set.end(), w) != set.end(); }

bool at(const Words& w, std::size_t i, List set) { return i < w.size() && in(w[i].text, set); }

std::optional<std::size_t> find(const Words& w, List set, std::size_t from = 0) {
  for (std::size_t i = from; i < w.size(); ++i)
    if (in(w[i].text, set)) return i;
  return std::nullopt;
}

bool has(const Words& w, List set) { return find(w, set).has_value(); }

// w[i..] starts with the words of `seq`, each matching one of its alternatives.
bool seq(const Words& w, std::size_t i, std::initializer_list<List> alternatives) {
  for (const auto& alt : alternatives) {
    if (!at(w, i, alt)) return false;
    ++i;
  }
  return true;
}

bool seqAnywhere(const Words& w, std::initializer_list<List> alternatives) {
  for (std::size_t i = 0; i < w.size(); ++i)
    if (seq(w, i, alternatives)) return true;
  return false;
}

// Words that carry no meaning for the robot wherever they are.
const List kFillers = {"please", "cobot", "hey", "hi", "hello", "kindly", "um", "uh", "er", "erm", "hmm", "oh"};
const List kGotoVerbs = {"go", "head", "drive", "move", "navigate", "come", "visit", "return", "proceed", "travel"};
const List kDeliverVerbs = {"take", "bring", "deliver", "carry", "fetch", "get", "drop", "transport", "send"};
const List kEscortVerbs = {"escort", "lead", "guide", "walk", "accompany", "show"};
const List kMessageVerbs = {"tell", "remind", "inform", "notify", "message", "let", "give", "say"};
// A "to" followed by one of these is an infinitive ("I need to get to ..."), not a destination.
const List kInfinitives = {"get",   "go",   "be",    "know", "join", "cancel", "see",  "have",  "attend", "take",
                           "bring", "find", "visit", "meet", "ask",  "do",     "make", "start", "head"};
const List kClauseEnd = {"and",    "then",  "because", "so",  "but",  "if",    "can", "could", "would", "will",
                         "thanks", "thank", "by",      "via", "with", "using", "for", "or",    "where", "when"};
const List kDeterminers = {"the",  "a",    "an",  "my",  "this", "these", "that", "those",
                           "some", "your", "our", "his", "her",  "their", "its"};
const List kDeictic = {"this", "it", "that", "these", "them", "those", "him", "her", "stuff", "thing"};
const List kNoWords = {"no", "none", "nope", "nah", "wrong", "incorrect", "negative", "nothing", "bye", "goodbye"};
const List kYesWords = {"yes",     "yeah",    "yep",   "yup",        "ya",          "yea",        "sure",
                        "correct", "right",   "ok",    "absolutely", "affirmative", "definitely", "exactly",
                        "indeed",  "perfect", "great", "fine",       "alright",     "true"};
// "I am X" is a name only when X is not one of these.
const List kNotNames = {"a",       "an",    "the",    "not",     "here",  "there",  "done",  "fine",     "good",
                        "ok",      "sorry", "busy",   "free",    "ready", "lost",   "new",   "back",     "just",
                        "so",      "very",  "also",   "in",      "at",    "from",   "with",  "on",       "to",
                        "afraid",  "sure",  "glad",   "happy",   "late",  "hungry", "tired", "finished", "interested",
                        "alright", "well",  "right",  "correct", "wrong", "it",     "that",  "this",     "all",
                        "yes",     "no",    "your",   "you",     "is",    "am",     "are",   "looking",  "going",
                        "the",     "still", "really", "is"};
const List kNameEnd = {"and", "i",    "can", "could", "would", "please", "thanks", "thank", "the", "to",    "from",
                       "is",  "am",   "are", "who",   "what",  "where",  "cancel", "take",  "go",  "bring", "tell",
                       "not", "here", "my",  "your",  "a",     "an",     "so",     "but",   "yes", "no"};

bool isVerb(std::string_view w) {
  return in(w, kGotoVerbs) || in(w, kDeliverVerbs) || in(w, kEscortVerbs) || in(w, kMessageVerbs);
}

struct Span {
  std::size_t begin = 0;
  std::size_t end = 0;
  bool empty() const { return begin >= end; }
};

// Index just past the phrase that starts at `from`, ending before any of `stops`.
std::size_t phraseEnd(const Words& w, std::size_t from, List stops) {
  std::size_t i = from;
  while (i < w.size() && !in(w[i].text, stops) && !in(w[i].text, kClauseEnd)) ++i;
  return i;
}

// Drops words at both ends that name no place or thing ("me", "over", "there").
Span trim(const Words& w, Span s) {
  const List kEdge = {"me", "us", "over", "there", "back", "down", "up", "along", "now", "off", "right"};
  while (!s.empty() && in(w[s.begin].text, kEdge)) ++s.begin;
  while (!s.empty() && in(w[s.end - 1].text, kEdge)) --s.end;
  return s;
}

// The phrase after the first of `markers` (after index `from`) that is not an infinitive "to".
std::optional<Span> phraseAfter(const Words& w, List markers, std::size_t from, List stops) {
  for (std::size_t i = from; i < w.size(); ++i) {
    if (!in(w[i].text, markers)) continue;
    if (w[i].text == "to" && at(w, i + 1, kInfinitives)) continue;
    Span s = trim(w, {i + 1, phraseEnd(w, i + 1, stops)});
    if (!s.empty()) return s;
  }
  return std::nullopt;
}

std::string text(const Words& w, Span s) { return joinText(w, s.begin, s.end); }

// "these papers" -> "papers"; "this" -> "" (the thing the speaker hands over).
std::string objectOf(const Words& w, Span s) {
  while (!s.empty() && in(w[s.begin].text, kDeterminers)) ++s.begin;
  if (s.empty() || (s.end - s.begin == 1 && in(w[s.begin].text, kDeictic))) return {};
  return text(w, s);
}

// Removes the words of "later" and "now" clauses; true if a later clause was found.
// A later clause that opens the sentence runs up to the task verb, one after it to the end.
bool removeTimeClauses(Words& w) {
  bool later = false;
  for (std::size_t i = 0; i < w.size();) {
    const std::string& t = w[i].text;
    const bool marker =
        in(t, {"later", "afterwards", "afterward"}) ||
        (t == "after" && at(w, i + 1, {"you", "your", "this", "that", "the", "finishing", "current", "i"})) ||
        (t == "once" && at(w, i + 1, {"you", "your", "this", "that"})) ||
        (t == "when" && at(w, i + 1, {"you", "your"}) &&
         (at(w, i + 2, {"are", "finish", "finished", "have", "get", "done", "free", "re", "is"})));
    if (marker) {
      later = true;
      std::size_t end = w.size();
      if (t != "later" && t != "afterwards" && t != "afterward") {
        for (std::size_t j = i + 1; j < w.size(); ++j)
          if (isVerb(w[j].text) && !in(w[j].text, {"get", "let", "give", "say"})) {
            end = j;
            break;
          }
      } else {
        end = i + 1;
        if (at(w, end, {"on"})) ++end;
      }
      w.erase(w.begin() + static_cast<long>(i), w.begin() + static_cast<long>(end));
      continue;
    }
    std::size_t n = 0;
    if (in(t, {"now", "immediately", "asap"}))
      n = 1;
    else if (seq(w, i, {{"right", "straight"}, {"away", "now"}}) || seq(w, i, {{"at"}, {"once"}}))
      n = 2;
    if (n > 0) {
      w.erase(w.begin() + static_cast<long>(i), w.begin() + static_cast<long>(i + n));
      continue;
    }
    ++i;
  }
  return later;
}

std::string titleCase(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}

std::string nameAt(const Words& w, std::size_t i) {
  std::string name;
  for (std::size_t n = 0; i < w.size() && n < 3 && !in(w[i].text, kNameEnd) && !isNumber(w[i].text); ++i, ++n)
    name += (name.empty() ? "" : " ") + titleCase(w[i].raw);
  return name;
}

std::string speakerName(const Words& w) {
  for (std::size_t i = 0; i < w.size(); ++i) {
    std::size_t start = 0;
    if (seq(w, i, {{"name"}, {"is"}}))
      start = i + 2;
    else if (seq(w, i, {{"call"}, {"me"}}))
      start = i + 2;
    else if (seq(w, i, {{"i"}, {"am"}}) && i + 2 < w.size() && !at(w, i + 2, kNotNames) &&
             !w[i + 2].text.ends_with("ing"))
      start = i + 2;
    else if (i == 0 && seq(w, i, {{"this", "it"}, {"is"}}) && !at(w, i + 2, kNotNames) && !at(w, i + 2, kYesWords) &&
             !at(w, i + 2, kNoWords))
      start = i + 2;
    if (start > 0 && start < w.size()) {
      std::string name = nameAt(w, start);
      if (!name.empty()) return name;
    }
  }
  return {};
}

std::vector<std::string_view> personWordsIn(const Lexicon& lex) {
  return {lex.person_words.begin(), lex.person_words.end()};
}

// Recipient and message of "tell X (that) M", "let X know (that) M", "give X a message saying M",
// "remind X that M", "say to X that M".
bool readMessage(const Words& w, std::size_t v, const Lexicon& lex, TaskRequest& task) {
  const std::string& verb = w[v].text;
  std::size_t r = v + 1;
  if (verb == "say" && at(w, r, {"to"})) ++r;
  if (verb == "give" || verb == "let" || verb == "say") {
    if (verb == "give" && !seqAnywhere(w, {{"message", "note"}})) return false;
    if (verb == "let" && !has(w, {"know"})) return false;
    if (verb == "say" && r == v + 1) return false;
  }
  if (at(w, r, {"me", "us"})) return false;
  const auto known = personWordsIn(lex);
  std::size_t rend = r;
  while (rend < w.size() && std::find(known.begin(), known.end(), w[rend].text) != known.end()) ++rend;
  if (rend == r) {  // not in the lexicon: the recipient runs to a marker close by, else one word
    rend = r + 1;
    for (std::size_t j = r + 1; j < std::min(w.size(), r + 3); ++j)
      if (in(w[j].text, {"that", "about", "know", "a", "saying"})) {
        rend = j;
        break;
      }
  }
  if (rend > w.size() || r >= w.size()) return false;
  task.recipient = joinText(w, r, rend);
  std::size_t m = rend;
  if (verb == "let") m = *find(w, {"know"}, rend) + 1;
  if (verb == "give") {
    m = *find(w, {"message", "note"}, rend) + 1;
  }
  if (at(w, m, {"saying", "that", "about", ":"})) ++m;
  task.message = joinRaw(w, m, w.size());
  task.type = TaskType::DeliverMessage;
  task.destination = task.recipient;
  return true;
}

// "take the stapler to 7401 and the mug to 7420": two or more (object, place) legs.
std::vector<Leg> readLegs(const Words& w, std::size_t from) {
  std::vector<Leg> legs;
  std::size_t i = from;
  while (i < w.size()) {
    std::size_t end = i;
    while (end < w.size() && w[end].text != "and") ++end;
    const auto to = find(w, {"to", "at"}, i);
    if (!to || *to >= end) return {};
    std::string object = objectOf(w, {i, *to});
    Span place = trim(w, {*to + 1, end});
    if (object.empty() || place.empty() || isVerb(w[i].text)) return {};
    legs.push_back({object, text(w, place)});
    i = end + 1;
  }
  return legs.size() >= 2 ? legs : std::vector<Leg>{};
}

// Reads a request for a task from the words, if there is one.
std::optional<TaskRequest> readTask(const Words& w, const Lexicon& lex) {
  TaskRequest task;
  const List kPlaceStops = {"from"};
  if (const auto tp = find(w, {"telepresence"})) {
    task.type = TaskType::Telepresence;
    if (auto s = phraseAfter(w, {"in", "at", "to", "into", "join", "attend"}, 0, {"from"}))
      task.destination = text(w, *s);
    return task;
  }
  // Escort: "take me to", "show me the way to", "guide me".
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    if (!at(w, i + 1, {"me", "us"})) continue;
    const bool escort =
        in(w[i].text, kEscortVerbs) ||
        (in(w[i].text, {"take", "bring"}) &&
         (i + 2 == w.size() || at(w, i + 2, {"to", "over", "back", "down", "up", "along", "around", "with", "into"})));
    if (!escort) continue;
    task.type = TaskType::DeliverObject;
    task.escort = true;
    task.start = std::string(kHere);
    if (auto s = phraseAfter(w, {"to", "into"}, 0, kPlaceStops)) task.destination = text(w, *s);
    return task;
  }
  for (std::size_t v = 0; v < w.size(); ++v) {
    const std::string& verb = w[v].text;
    if (in(verb, kMessageVerbs)) {
      if (readMessage(w, v, lex, task)) return task;
      continue;
    }
    const bool get_to = verb == "get" && at(w, v + 1, {"to"});
    if (in(verb, kGotoVerbs) || get_to) {
      task.type = TaskType::GoToLocation;
      if (auto s = phraseAfter(w, {"to", "into", "toward", "towards"}, v + 1, kPlaceStops)) {
        task.destination = text(w, *s);
      } else {
        std::size_t b = v + 1;
        while (at(w, b, {"over", "back", "down", "up", "see", "by", "and", "straight", "on", "visit"})) ++b;
        task.destination = text(w, trim(w, {b, phraseEnd(w, b, kPlaceStops)}));
      }
      return task;
    }
    if (in(verb, kDeliverVerbs)) {
      task.type = TaskType::DeliverObject;
      std::size_t b = v + 1;
      if (at(w, b, {"off", "up"})) ++b;
      if (at(w, b, {"me", "us"})) {
        task.destination = std::string(kHere);
        ++b;
      }
      if (auto legs = readLegs(w, b); !legs.empty()) {
        task.type = TaskType::MultiObjectDeliver;
        task.legs = std::move(legs);
        if (auto s = phraseAfter(w, {"from"}, v + 1, {"to"})) task.start = text(w, *s);
        return task;
      }
      const std::size_t object_end =
          phraseEnd(w, b, {"to", "from", "at", "in", "into", "over", "back", "down", "up", "for"});
      task.object = objectOf(w, {b, object_end});
      if (auto s = phraseAfter(w, {"from"}, v + 1, {"to", "at"}))
        task.start = text(w, *s);
      else
        task.start = std::string(kHere);
      if (auto s = phraseAfter(w, {"to", "into", "at", "in"}, object_end, kPlaceStops)) task.destination = text(w, *s);
      return task;
    }
  }
  return std::nullopt;
}

bool complete(const TaskRequest& t) {
  if (!t.type) return false;
  switch (*t.type) {
    case TaskType::GoToLocation:
    case TaskType::Telepresence: return !t.destination.empty();
    case TaskType::DeliverObject: return !t.destination.empty() && (t.escort || !t.object.empty() || t.start == kHere);
    case TaskType::DeliverMessage: return !t.recipient.empty() && !t.message.empty();
    case TaskType::MultiObjectDeliver: return t.legs.size() >= 2;
  }
  return false;
}

bool isInquiry(const Words& w) {
  const bool wh = has(w, {"what", "where", "whats", "wheres"}) || seq(w, 0, {{"tell"}, {"me"}});
  const bool you = has(w, {"you", "your"});
  const bool state = has(w, {"doing", "going", "headed", "heading", "task", "up", "working", "job", "carrying",
                             "delivering", "off", "bringing", "mission", "destination", "busy"});
  return (wh && you && state) || seqAnywhere(w, {{"are"}, {"you"}, {"busy", "free", "available"}}) ||
         has(w, {"status"});
}

bool isGotIt(const Words& w) {
  return seqAnywhere(w, {{"got"}, {"it", "the", "my", "this", "that", "them", "everything", "your"}}) ||
         has(w, {"received"}) || seqAnywhere(w, {{"i"}, {"have"}, {"it", "them"}}) ||
         seqAnywhere(w, {{"take"}, {"it"}, {"from"}, {"here"}}) || seqAnywhere(w, {{"is", "are"}, {"mine"}});
}

std::optional<Intent> yesOrNo(const Words& w) {
  if (seqAnywhere(w, {{"never"}, {"mind"}}) || seqAnywhere(w, {{"forget"}, {"it"}}) ||
      seqAnywhere(w, {{"that"}, {"is"}, {"all"}}))
    return Intent::No;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i].text == "not" && (at(w, i + 1, kYesWords) || at(w, i + 1, {"it", "really", "quite"}))) return Intent::No;
    if (in(w[i].text, kNoWords)) return Intent::No;
    if (in(w[i].text, kYesWords)) return Intent::Yes;
  }
  if (seqAnywhere(w, {{"of"}, {"course"}}) || seqAnywhere(w, {{"go"}, {"ahead"}}) ||
      seqAnywhere(w, {{"sounds"}, {"good"}}))
    return Intent::Yes;
  return std::nullopt;
}

}  // namespace

std::string_view toString(Intent intent) {
  switch (intent) {
    case Intent::Inquiry: return "INQUIRY";
    case Intent::NewTaskNow: return "NEW_TASK_NOW";
    case Intent::NewTaskLater: return "NEW_TASK_LATER";
    case Intent::CancelTask: return "CANCEL_TASK";
    case Intent::Yes: return "YES";
    case Intent::No: return "NO";
    case Intent::Name: return "NAME";
    case Intent::Thanks: return "THANKS";
    case Intent::ThanksGotIt: return "THANKS_GOT_IT";
    case Intent::Unknown: return "UNKNOWN";
  }
  return "UNKNOWN";
}

std::optional<Intent> parseIntent(std::string_view text) {
  for (Intent i : {Intent::Inquiry, Intent::NewTaskNow, Intent::NewTaskLater, Intent::CancelTask, Intent::Yes,
                   Intent::No, Intent::Name, Intent::Thanks, Intent::ThanksGotIt, Intent::Unknown})
    if (toString(i) == text) return i;
  return std::nullopt;
}

Parse parse(std::string_view input, const Lexicon& lexicon) {
  Parse out;
  Words w = readSpokenNumbers(tokenize(input));  // before the fillers go: "seventy four oh five"
  std::erase_if(w, [](const Word& word) { return in(word.text, kFillers); });
  out.text = joinText(w, 0, w.size());
  out.raw = joinRaw(w, 0, w.size());
  if (w.empty()) return out;

  out.name = speakerName(w);
  auto result = [&](Intent intent, double score) {
    out.intent = intent;
    out.score = score;
    return out;
  };
  if (has(w, {"cancel", "abort", "scrap"}) || seqAnywhere(w, {{"call"}, {"off"}}))
    return result(Intent::CancelTask, 1.0);
  if (isGotIt(w)) return result(Intent::ThanksGotIt, 1.0);

  Words rest = w;
  const bool later = removeTimeClauses(rest);
  if (auto task = readTask(rest, lexicon)) {
    out.task = std::move(*task);
    return result(later ? Intent::NewTaskLater : Intent::NewTaskNow, complete(out.task) ? 1.0 : 0.8);
  }
  if (isInquiry(w)) return result(Intent::Inquiry, 1.0);
  if (later) {
    // "do it after your current task": the request made before, moved after the current task.
    std::erase_if(rest, [](const Word& word) {
      return in(word.text, {"do", "it", "that", "then", "ok", "yes", "yeah", "fine", "instead", "so", "and", "the",
                            "task", "same"});
    });
    if (rest.empty()) return result(Intent::NewTaskLater, 0.9);
  }
  if (at(w, 0, kNoWords)) return result(Intent::No, 1.0);
  if (has(w, {"thanks", "thank", "cheers", "appreciate"})) return result(Intent::Thanks, 1.0);
  if (!out.name.empty()) return result(Intent::Name, 1.0);
  if (auto yn = yesOrNo(w)) return result(*yn, 1.0);
  return out;
}

Parse parseBest(const std::vector<Hypothesis>& nbest, const Lexicon& lexicon) {
  constexpr std::size_t kMaxHypotheses = 10;
  Parse best;
  double best_score = -1.0;
  for (std::size_t i = 0; i < std::min(nbest.size(), kMaxHypotheses); ++i) {
    Parse p = parse(nbest[i].text, lexicon);
    const double confidence = std::clamp(nbest[i].confidence, 0.0, 1.0);
    p.score *= confidence;
    // An unparsed top hypothesis still counts, so its raw words can answer a slot question.
    const double rank = p.intent == Intent::Unknown ? confidence * 1e-3 : p.score;
    if (rank > best_score) {
      best_score = rank;
      best = std::move(p);
    }
  }
  return best;
}

std::optional<std::size_t> parseChoice(std::string_view input, std::size_t count) {
  static constexpr std::string_view kOrdinals[5][4] = {{"first", "one", "1", "1st"},
                                                       {"second", "two", "2", "2nd"},
                                                       {"third", "three", "3", "3rd"},
                                                       {"fourth", "four", "4", "4th"},
                                                       {"fifth", "five", "5", "5th"}};
  const Words w = tokenize(input);
  if (count > 0 && has(w, {"last"})) return count - 1;
  for (std::size_t k = 0; k < std::min<std::size_t>(count, 5); ++k)
    for (std::string_view word : kOrdinals[k])
      if (has(w, {word})) return k;
  return std::nullopt;
}

std::string slotPhrase(const Parse& p) {
  if (!p.task.destination.empty() && p.task.destination != kHere) return p.task.destination;
  const Words w = tokenize(p.text);
  const List kLead = {"to",  "it",  "is",    "at", "in",   "into", "i",  "think",  "mean",   "meant", "maybe", "go",
                      "you", "can", "could", "ok", "well", "its",  "so", "please", "should", "want",  "would", "like"};
  Span s{0, w.size()};
  while (!s.empty() && in(w[s.begin].text, kLead)) ++s.begin;
  while (!s.empty() && in(w[s.end - 1].text, {"please", "thanks", "thank", "you"})) --s.end;
  return text(w, s);
}

std::string objectPhrase(const Parse& p) {
  if (!p.task.object.empty()) return p.task.object;
  const Words w = tokenize(slotPhrase(p));
  return objectOf(w, {0, w.size()});
}

}  // namespace cobot::dialog
