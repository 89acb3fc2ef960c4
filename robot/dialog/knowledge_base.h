// Grounding: a knowledge base of weighted relations between what people say and the
// building's places and people, in the spirit of Kollar, Perera & Veloso 2013 ("Learning
// environmental knowledge from task-based human-robot dialog").
//
// Relations are (kind, phrase, target, weight): PlaceName "the meeting room" -> "7405",
// PersonName "manuela" -> "Manuela Veloso". They are seeded from the map (ids, display names,
// aliases, kinds such as "kitchen", occupants' full, first and last names, whose office is the
// place a person phrase leads to). Grounding a phrase scores every target as
//   score(t) = max over relations r to t of  weight(r) * similarity(phrase, r.phrase)^4
// and turns scores into probabilities against a fixed mass for "something I do not know":
//   P(t) = score(t) / (sum of scores + unknown_mass).
// The dialog confirms the best grounding when P is below `confirm_below`, offers candidates
// when it is below `offer_below`, and calls confirm() when the user agrees, which raises the
// relation's weight (or learns a new phrase), so the same phrase is not asked about again.
// Optionally persisted in SQLite (write-through); learned weights survive restarts and the
// map's seeds never overwrite them.
#pragma once

#include "common/map.h"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace cobot::dialog {

enum class RelationKind { PlaceName = 0, PersonName = 1 };

struct KnowledgeOptions {
  double confirm_below = 0.8;  // accept without asking at or above this probability
  double offer_below = 0.4;    // below this, offer candidates instead of one confirmation
  double min_offer = 0.05;     // candidates below this probability are not offered
  std::size_t max_candidates = 3;
  double unknown_mass = 1.0;    // score of "a place I do not know"
  double min_similarity = 0.6;  // phrases less similar than this do not match at all
  double confirm_boost = 10.0;  // added to a confirmed relation (new phrases start here): as sure as a room number
  double reject_factor = 0.5;   // a rejected relation's weight is multiplied by this
  // Seed weights from the map.
  double id_weight = 10.0;
  double name_weight = 3.0;
  double alias_weight = 2.0;
  double kind_weight = 1.0;
  double full_name_weight = 5.0;
  double first_name_weight = 3.0;
  double last_name_weight = 2.0;
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct Candidate {
  std::string target;  // place id (PlaceName) or person's full name (PersonName)
  double probability = 0.0;
  std::string via_person;  // set when a place was reached through a person ("manuela" -> her office)
};

enum class Decision { Accept, Confirm, Choose, Unknown };

struct Grounding {
  std::string phrase;                 // as asked
  std::vector<Candidate> candidates;  // most probable first, at most max_candidates, P >= min_offer
  Decision decision = Decision::Unknown;
  const Candidate* best() const { return candidates.empty() ? nullptr : &candidates.front(); }
};

// The map passed in must outlive the knowledge base.
class KnowledgeBase {
 public:
  // In memory, seeded from the map.
  explicit KnowledgeBase(const Map& map, KnowledgeOptions options = {});
  // Backed by the SQLite file at `path` (created if absent); an error names the file and why.
  static std::variant<KnowledgeBase, std::string> open(const std::filesystem::path& path, const Map& map,
                                                       KnowledgeOptions options = {});
  KnowledgeBase(KnowledgeBase&&) noexcept;
  KnowledgeBase& operator=(KnowledgeBase&&) noexcept;
  ~KnowledgeBase();

  // A place phrase ("the meeting room", "room 7405", "manuela's office", "brian") -> place ids.
  Grounding groundPlace(std::string_view phrase) const;
  // A person phrase ("manuela", "veloso") -> full names.
  Grounding groundPerson(std::string_view phrase) const;
  // The office of a person (full name), if the map has one.
  std::optional<std::string> officeOf(std::string_view person) const;

  // The user agreed that `phrase` means `target`: raise the weight, or learn the phrase.
  void confirm(RelationKind kind, std::string_view phrase, std::string_view target);
  // The user said `phrase` does not mean `target`: lower the weight of that relation.
  void reject(RelationKind kind, std::string_view phrase, std::string_view target);
  // The weight of (kind, phrase, target), 0 if there is no such relation.
  double weight(RelationKind kind, std::string_view phrase, std::string_view target) const;

  // Lower-case words of people's names, for the parser's Lexicon.
  std::vector<std::string> personWords() const;

  const KnowledgeOptions& options() const;
  // The last failed write to the SQLite file, if any (learning goes on in memory).
  std::optional<std::string> storageError() const;

 private:
  struct Impl;
  explicit KnowledgeBase(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// How the robot names a place: "Room 7405" for a numeric id, else its display name ("Elevator");
// the id itself if the map does not have it.
std::string placeLabel(const Map& map, std::string_view id);

// The canonical form a phrase is stored and compared in: normalised words without leading
// articles, and "room"/"office" dropped before a number ("The Room 7405" -> "7405").
std::string normalizePhrase(std::string_view phrase);

// Similarity of a normalised query to a stored phrase in [0, 1]: 1 when equal, 0 when the
// query names numbers the phrase does not have, else the larger of a character edit ratio and
// a typo-tolerant word overlap (Dice, one edit allowed in words of four letters or more).
double phraseSimilarity(std::string_view query, std::string_view phrase);

}  // namespace cobot::dialog
