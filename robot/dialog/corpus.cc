#include "robot/dialog/corpus.h"

#include "common/text.h"

#include <array>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cobot::dialog {
namespace {

const std::vector<std::string> kObjects{"a coffee",     "the stapler", "my laptop",  "these papers", "the mail",
                                        "a package",    "the keys",    "some water", "the charger",  "a book",
                                        "the printout", "a box",       "my badge",   "the tea",      "two cups"};
const std::vector<std::string> kMessages{"the meeting moved to three", "lunch is ready",
                                         "the visitors are here",      "call me back",
                                         "the printer is fixed",       "the seminar starts at noon"};

template <typename T>
const T& pick(const std::vector<T>& from, std::mt19937& rng) {
  return from[std::uniform_int_distribution<std::size_t>(0, from.size() - 1)(rng)];
}

std::string placePhrase(const Map& map, std::mt19937& rng) {
  const Place& p = pick(map.places(), rng);
  std::vector<std::string> forms{p.id, "room " + p.id, asciiLower(p.name)};
  if (isNumber(p.id)) {
    forms.push_back(roomNumberInWords(p.id, false));
    forms.push_back(roomNumberInWords(p.id, true));
    forms.push_back("room " + roomNumberInWords(p.id, false));
  }
  forms.insert(forms.end(), p.aliases.begin(), p.aliases.end());
  if (!p.occupant.empty()) {
    const std::string first = p.occupant.substr(0, p.occupant.find(' '));
    forms.push_back(p.occupant + "'s office");
    forms.push_back(first + "'s office");
  }
  return pick(forms, rng);
}

std::string personPhrase(const Map& map, std::mt19937& rng) {
  std::vector<std::string> people;
  for (const auto& p : map.places())
    if (!p.occupant.empty()) people.push_back(p.occupant), people.push_back(p.occupant.substr(0, p.occupant.find(' ')));
  return people.empty() ? std::string("alex") : pick(people, rng);
}

}  // namespace

std::vector<Phrasing> loadPhrasings(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot be read");
  std::vector<Phrasing> out;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line.front() == '#') continue;
    const auto where = path.string() + ":" + std::to_string(n) + ": ";
    std::vector<std::string> cols;
    std::istringstream fields(line);
    for (std::string c; std::getline(fields, c, '\t');) cols.push_back(c);
    if (cols.size() != 4)
      throw std::runtime_error(where + "expected 4 tab-separated columns, not " + std::to_string(cols.size()));
    const auto intent = parseIntent(cols[1]);
    if (!intent) throw std::runtime_error(where + "unknown intent '" + cols[1] + "'");
    for (std::size_t at = cols[0].find('{'); at != std::string::npos; at = cols[0].find('{', at + 1)) {
      const auto close = cols[0].find('}', at);
      const std::string name = close == std::string::npos ? "" : cols[0].substr(at + 1, close - at - 1);
      static const std::array<std::string_view, 7> kKnown{"place",  "place2",  "start",  "person",
                                                          "object", "object2", "message"};
      if (std::find(kKnown.begin(), kKnown.end(), name) == kKnown.end())
        throw std::runtime_error(where + "unknown placeholder '{" + name + "}'");
    }
    out.push_back({cols[0], *intent, cols[2], cols[3], n});
  }
  return out;
}

std::string fillIn(const Phrasing& phrasing, const Map& map, std::mt19937& rng) {
  std::string out;
  const std::string& t = phrasing.text;
  for (std::size_t i = 0; i < t.size();) {
    if (t[i] != '{') {
      out.push_back(t[i++]);
      continue;
    }
    const auto close = t.find('}', i);
    const std::string name = t.substr(i + 1, close - i - 1);
    if (name == "place" || name == "place2" || name == "start")
      out += placePhrase(map, rng);
    else if (name == "person")
      out += personPhrase(map, rng);
    else if (name == "object" || name == "object2")
      out += pick(kObjects, rng);
    else
      out += pick(kMessages, rng);
    i = close + 1;
  }
  return out;
}

WordClasses wordClassesOf(const Map& map) {
  static const std::set<std::string> kCommon{"the", "a", "room", "office", "of", "and", "s"};
  WordClasses c;
  const auto add = [&](std::set<std::string>& into, const std::string& text) {
    for (const auto& w : tokenize(text))
      if (!kCommon.count(w.text) && !isNumber(w.text)) into.insert(w.text);
  };
  for (const auto& p : map.places()) {
    add(c.place_words, p.name);
    for (const auto& a : p.aliases) add(c.place_words, a);
    add(c.person_words, p.occupant);
  }
  return c;
}

std::vector<IntentExample> examplesOf(const std::vector<Phrasing>& phrasings, const Map& map, int copies,
                                      unsigned seed) {
  std::mt19937 rng(seed);
  const WordClasses classes = wordClassesOf(map);
  std::vector<IntentExample> out;
  for (const auto& p : phrasings) {
    const bool filled = p.text.find('{') != std::string::npos;
    for (int i = 0; i < (filled ? copies : 1); ++i)
      out.push_back({intentFeatures(fillIn(p, map, rng), classes), p.intent});
  }
  return out;
}

std::filesystem::path defaultCorpusPath() { return COBOT_INTENT_CORPUS; }
std::filesystem::path defaultIntentModelPath() { return COBOT_INTENT_MODEL; }

}  // namespace cobot::dialog
