// The dialog parser: one utterance (or a recognizer's n-best list) -> the paper's action
// (INQUIRY, NEW_TASK_NOW, NEW_TASK_LATER, CANCEL_TASK) or a dialog act (yes, no, a name,
// thanks, "thanks, I got it"), with the task's arguments as the phrases the user said
// ("the meeting room", "manuela"); grounding them to places is the knowledge base's job.
//
// Hand-written and principled: normalised words (text.h), keyword patterns for the intent,
// slot phrases delimited by prepositions and clause markers. A "later" clause ("once you are
// done", "after your current task", "later") makes a request NEW_TASK_LATER and is removed
// before slots are read; "now"/"right away" likewise. Never throws; garbage gives UNKNOWN.
#pragma once

#include "common/task.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cobot::dialog {

enum class Intent {
  Inquiry,
  NewTaskNow,
  NewTaskLater,
  CancelTask,
  Yes,
  No,
  Name,
  Thanks,
  ThanksGotIt,  // the owner received the delivery the robot carries
  Unknown,
};

std::string_view toString(Intent intent);  // "NEW_TASK_NOW", ...
std::optional<Intent> parseIntent(std::string_view text);

// A place phrase that means where the robot is now ("bring this", "take me", "bring me X").
inline constexpr std::string_view kHere = "here";

struct Leg {  // one object of a MultiObjectDeliver and where it goes
  std::string object;
  std::string place;
  bool operator==(const Leg&) const = default;
};

struct TaskRequest {
  std::optional<TaskType> type;  // unset: "do it after your current task" (the previous request)
  bool escort = false;           // DeliverObject of the speaker ("take me to ...")
  std::string destination;       // phrase as said, kHere, or empty when not said
  std::string start;             // pick-up place phrase, kHere, or empty
  std::string object;            // "stapler"; empty for "this"/"it" (then start is kHere)
  std::string recipient;         // DeliverMessage: the person phrase ("manuela")
  std::string message;           // DeliverMessage text, as written
  std::vector<Leg> legs;         // MultiObjectDeliver: two or more
  bool operator==(const TaskRequest&) const = default;
};

struct Hypothesis {
  std::string text;
  double confidence = 1.0;  // 0..1
};

struct Parse {
  Intent intent = Intent::Unknown;
  TaskRequest task;
  std::string name;    // the speaker's name when said ("my name is Adam", "I'm Adam")
  std::string text;    // the normalised words
  std::string raw;     // the words as written
  double score = 0.0;  // recognizer confidence x how completely the text parsed
};

// Words the parser should read as people's names (first and last names from the map), so
// "tell joydeep biswas the robot is charged" splits into recipient and message.
struct Lexicon {
  std::vector<std::string> person_words;  // lower case
};

Parse parse(std::string_view text, const Lexicon& lexicon = {});
// The hypothesis whose confidence x parse completeness is highest (first on ties).
Parse parseBest(const std::vector<Hypothesis>& nbest, const Lexicon& lexicon = {});

// A choice among `count` offered options: "the first one", "number 2", "second", "2".
std::optional<std::size_t> parseChoice(std::string_view text, std::size_t count);

// The place or thing a bare slot answer names: "to the kitchen please" -> "the kitchen".
std::string slotPhrase(const Parse& parse);
// The thing a bare slot answer names, without determiners: "the stapler please" -> "stapler".
std::string objectPhrase(const Parse& parse);

}  // namespace cobot::dialog
