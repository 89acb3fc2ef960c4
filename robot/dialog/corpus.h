// The dialog's training corpus (robot/dialog/corpus/phrasings.tsv): phrasings with their intent,
// task type and register, written with placeholders for the building's words, and how they are
// filled in from a map to give training utterances: a place in the forms people say it (its
// room number in digits or in words, "room ...", its name, an alias, its occupant's office), a
// person's name, an object, a message. Also the word classes of a map, for the intent model's
// features (intent_model.h).
#pragma once

#include "common/map.h"
#include "robot/dialog/intent_model.h"

#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace cobot::dialog {

struct Phrasing {
  std::string text;  // with placeholders: {place} {place2} {start} {person} {object} {object2} {message}
  Intent intent = Intent::Unknown;
  std::string type;       // task type name, or "-"
  std::string register_;  // polite, terse, casual, nonnative, disfluent, asr, typo, or a template's name
  std::size_t line = 0;   // in its file
};

// Throws std::runtime_error naming the file, the line and what is wrong (a wrong column count,
// an unknown intent, an unknown placeholder).
std::vector<Phrasing> loadPhrasings(const std::filesystem::path& path);

// `phrasing` with each placeholder filled from `map` at random (`rng`).
std::string fillIn(const Phrasing& phrasing, const Map& map, std::mt19937& rng);

WordClasses wordClassesOf(const Map& map);

// Training examples: every phrasing filled in `copies` times (different fills), as features.
std::vector<IntentExample> examplesOf(const std::vector<Phrasing>& phrasings, const Map& map, int copies,
                                      unsigned seed);

std::filesystem::path defaultCorpusPath();       // the corpus the project ships
std::filesystem::path defaultIntentModelPath();  // the model the build trains from it

}  // namespace cobot::dialog
