#include "robot/dialog/text.h"

#include "common/text.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <optional>
#include <utility>

namespace cobot::dialog {
namespace {

bool isWordByte(unsigned char c) { return std::isalnum(c) || c >= 0x80; }

std::string lower(std::string_view s) { return asciiLower(s); }

// Chat and recognizer spellings that stand for a plain word.
std::string_view canonicalSpelling(std::string_view w) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 12> kMap{{
      {"u", "you"},
      {"r", "are"},
      {"ur", "your"},
      {"pls", "please"},
      {"plz", "please"},
      {"thx", "thanks"},
      {"ty", "thanks"},
      {"okay", "ok"},
      {"k", "ok"},
      {"im", "i'm"},
      {"wanna", "want"},
      {"gonna", "going"},
  }};
  for (const auto& [from, to] : kMap)
    if (w == from) return to;
  return w;
}

void push(std::vector<Word>& out, std::string text, std::string raw) {
  if (out.size() < kMaxWords && !text.empty()) out.push_back({std::move(text), std::move(raw)});
}

// One written word with apostrophes -> one or two words.
void expand(std::vector<Word>& out, const std::string& raw) {
  const std::string word = std::string(canonicalSpelling(lower(raw)));
  const auto apos = word.find('\'');
  if (apos == std::string::npos) {
    push(out, word, raw);
    return;
  }
  const std::string base = word.substr(0, apos);
  const std::string tail = word.substr(apos + 1);
  const std::string raw_base = raw.substr(0, std::min(apos, raw.size()));
  if (tail == "t" && base.size() > 1 && base.back() == 'n') {  // don't, can't, won't
    std::string stem = base.substr(0, base.size() - 1);
    if (stem == "wo") stem = "will";
    if (stem == "ca") stem = "can";
    push(out, stem, stem);
    push(out, "not", "not");
    return;
  }
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 5> kTails{
      {{"m", "am"}, {"re", "are"}, {"ll", "will"}, {"ve", "have"}, {"d", "would"}}};
  for (const auto& [t, full] : kTails)
    if (tail == t) {
      push(out, base, raw_base);
      push(out, std::string(full), std::string(full));
      return;
    }
  if (tail == "s") {
    static constexpr std::array<std::string_view, 11> kIsWords{"it",   "that", "what", "where", "who", "there",
                                                               "here", "he",   "she",  "how",   "name"};
    push(out, base, raw_base);
    if (base == "let")
      push(out, "us", "us");
    else if (std::find(kIsWords.begin(), kIsWords.end(), base) != kIsWords.end())
      push(out, "is", "is");
    // else a possessive: "manuela's office" -> "manuela office"
    return;
  }
  std::string joined = base + tail;
  push(out, joined, raw_base + raw.substr(std::min(apos + 1, raw.size())));
}

}  // namespace

std::string capUtf8(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  std::size_t end = max_bytes;
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return std::string(text.substr(0, end));
}

std::vector<Word> tokenize(std::string_view input) {
  const std::string text = capUtf8(input, kMaxUtteranceBytes);
  std::vector<Word> out;
  std::string current;
  auto flush = [&] {
    // Apostrophes only count inside a word.
    while (!current.empty() && current.back() == '\'') current.pop_back();
    while (!current.empty() && current.front() == '\'') current.erase(current.begin());
    if (!current.empty()) expand(out, current);
    current.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    // U+2019 (right single quotation mark) is how many keyboards type an apostrophe.
    if (c == 0xE2 && i + 2 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0x80 &&
        static_cast<unsigned char>(text[i + 2]) == 0x99) {
      current.push_back('\'');
      i += 2;
    } else if (c == '\'') {
      current.push_back('\'');
    } else if (isWordByte(c)) {
      current.push_back(static_cast<char>(c));
    } else {
      flush();
    }
  }
  flush();
  return out;
}

std::string joinText(const std::vector<Word>& words, std::size_t begin, std::size_t end) {
  std::string out;
  for (std::size_t i = begin; i < std::min(end, words.size()); ++i) {
    if (!out.empty()) out.push_back(' ');
    out += words[i].text;
  }
  return out;
}

std::string joinRaw(const std::vector<Word>& words, std::size_t begin, std::size_t end) {
  std::string out;
  for (std::size_t i = begin; i < std::min(end, words.size()); ++i) {
    if (!out.empty()) out.push_back(' ');
    out += words[i].raw;
  }
  return out;
}

bool isNumber(std::string_view word) {
  return !word.empty() && std::all_of(word.begin(), word.end(), [](char c) { return c >= '0' && c <= '9'; });
}

namespace {

constexpr std::array<std::string_view, 10> kDigitWords{"zero", "one", "two",   "three", "four",
                                                       "five", "six", "seven", "eight", "nine"};
constexpr std::array<std::string_view, 10> kTeenWords{"ten",     "eleven",  "twelve",    "thirteen", "fourteen",
                                                      "fifteen", "sixteen", "seventeen", "eighteen", "nineteen"};
constexpr std::array<std::string_view, 8> kTensWords{"twenty", "thirty",  "forty",  "fifty",
                                                     "sixty",  "seventy", "eighty", "ninety"};

template <std::size_t N>
std::optional<std::size_t> indexIn(const std::array<std::string_view, N>& list, std::string_view word) {
  const auto it = std::find(list.begin(), list.end(), word);
  return it == list.end() ? std::nullopt : std::optional(static_cast<std::size_t>(it - list.begin()));
}

std::optional<char> digitOf(std::string_view word) {
  if (word == "oh" || word == "o") return '0';
  if (const auto i = indexIn(kDigitWords, word)) return static_cast<char>('0' + *i);
  return std::nullopt;
}

// A number word's digits: "7", "12", "70"; "hundred" is not one (the caller reads it).
std::optional<std::string> digitsOf(std::string_view word) {
  if (isNumber(word) && word.size() <= 4) return std::string(word);
  if (const auto d = digitOf(word)) return std::string(1, *d);
  if (const auto i = indexIn(kTeenWords, word)) return "1" + std::string(1, static_cast<char>('0' + *i));
  if (const auto i = indexIn(kTensWords, word)) return std::string(1, static_cast<char>('2' + *i)) + "0";
  return std::nullopt;
}

}  // namespace

std::vector<Word> readSpokenNumbers(std::vector<Word> words, std::size_t min_digits) {
  std::vector<Word> out;
  for (std::size_t i = 0; i < words.size();) {
    // The run of number words from i, read into digits.
    std::string digits;
    std::size_t j = i;
    for (; j < words.size(); ++j) {
      const std::string& w = words[j].text;
      if (w == "hundred" && !digits.empty()) {
        digits += "00";
        continue;
      }
      auto d = digitsOf(w);
      if (!d) break;
      const bool after_hundred =
          digits.size() >= 2 && digits.ends_with("00") && j > i && words[j - 1].text == "hundred";
      // "seventy four": a tens word takes the unit after it; "seven hundred twelve" fills the hundred.
      if (after_hundred && d->size() <= 2) {
        digits.replace(digits.size() - d->size(), d->size(), *d);
        if (d->size() == 2 && d->back() == '0' && j + 1 < words.size())
          if (const auto unit = digitOf(words[j + 1].text); unit && *unit != '0') digits.back() = *unit, ++j;
        continue;
      }
      if (d->size() == 2 && d->back() == '0' && d->front() >= '2' && j + 1 < words.size())
        if (const auto unit = digitOf(words[j + 1].text);
            unit && *unit != '0' && words[j + 1].text != "oh" && words[j + 1].text != "o") {
          d->back() = *unit;
          ++j;
        }
      digits += *d;
    }
    if (j > i && digits.size() >= min_digits) {
      out.push_back({digits, digits});
      i = j;
    } else {
      out.push_back(std::move(words[i]));
      ++i;
    }
  }
  return out;
}

std::string roomNumberInWords(const std::string& id, bool digit_by_digit) {
  if (!isNumber(id)) return id;
  std::string out;
  const auto add = [&](std::string_view word) { out += (out.empty() ? "" : " ") + std::string(word); };
  if (digit_by_digit || id.size() != 4) {
    for (char c : id) add(kDigitWords[c - '0']);
    return out;
  }
  for (const std::string pair : {id.substr(0, 2), id.substr(2, 2)}) {
    const int tens = pair[0] - '0', unit = pair[1] - '0';
    if (tens == 0) {
      add("oh");
      add(kDigitWords[unit]);
    } else if (tens == 1) {
      add(kTeenWords[unit]);
    } else {
      add(kTensWords[tens - 2]);
      if (unit) add(kDigitWords[unit]);
    }
  }
  return out;
}

std::string spokenDigits(std::string_view text) {
  std::string digits;
  for (const auto& token : tokenize(text)) {
    if (isNumber(token.text))
      digits += token.text;
    else if (const auto d = digitOf(token.text); d && token.text != "o")
      digits.push_back(*d);
  }
  return digits;
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace cobot::dialog
