// Text normalisation for the dialog: what a speech recognizer or a keyboard gives becomes a
// short list of lower-case words. Input is capped (a 100 kB string costs no more than a
// sentence), split on punctuation and control bytes, contractions expanded ("i'm" -> "i am",
// "don't" -> "do not", possessive "manuela's" -> "manuela"), chat spellings mapped ("u" -> "you").
// Non-ASCII bytes stay inside words (they simply match nothing) and are never cut mid-character.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace cobot::dialog {

inline constexpr std::size_t kMaxUtteranceBytes = 512;
inline constexpr std::size_t kMaxWords = 64;

struct Word {
  std::string text;  // lower case, normalised ("am" for the "'m" of "I'm")
  std::string raw;   // as written, for names and messages ("Manuela")
};

// At most `max_bytes` of `text`, cut on a UTF-8 character boundary.
std::string capUtf8(std::string_view text, std::size_t max_bytes);

std::vector<Word> tokenize(std::string_view text);

// The words [begin, end) joined by single spaces, normalised or as written.
std::string joinText(const std::vector<Word>& words, std::size_t begin, std::size_t end);
std::string joinRaw(const std::vector<Word>& words, std::size_t begin, std::size_t end);

bool isNumber(std::string_view word);

// Room numbers said in words read as digits: each run of number words (and digits) that makes
// at least `min_digits` digits becomes one word of them. Digits ("seven four one two"), pairs
// ("seventy four twelve"), "oh" and "zero" ("seventy four oh five"), and "hundred" ("seventy
// four hundred", "seven hundred twelve") are read; a shorter run ("two coffees", "oh, go") stays
// as said.
std::vector<Word> readSpokenNumbers(std::vector<Word> words, std::size_t min_digits = 3);

// The other way: a room number as people say it, "7412" -> "seventy four twelve" (pairs of a
// four-digit number) or "seven four one two" (digit by digit); "7405" -> "seventy four oh five".
// Not a number: as it is.
std::string roomNumberInWords(const std::string& id, bool digit_by_digit);

// Every digit said, in order, words or figures: "1 2 3 4", "one two three four", "my PIN is oh
// seven 1 1" -> "0711" (a PIN is digits, not a number: "twelve" is not two of them).
std::string spokenDigits(std::string_view text);

// Levenshtein distance of two byte strings.
std::size_t editDistance(std::string_view a, std::string_view b);

}  // namespace cobot::dialog
