// Seeded random and mutated versions of a text file (YAML or JSON), for fuzzing the loaders of
// configuration, fleet, users, scenario, map and scheduling-problem files. A mutation is either
// on the bytes and lines (flips, truncation, duplicated, deleted, swapped or re-indented lines,
// hostile text spliced in) or on the parsed tree, emitted again (a value replaced by a huge
// number, NaN, infinity, a value of the wrong type, deep nesting, a very long or invalid UTF-8
// string; a key deleted, renamed or added; a list item duplicated or deleted), so that inputs
// get past the parser into the loader's own checks. The same seed and index give the same text.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace cobot::fuzz {

enum class TextSyntax { Yaml, Json, Plain };  // Plain: lines of text, no tree mutations

class TextMutator {
 public:
  // `seeds` are well-formed files of the format (the shipped ones); every input starts from one.
  TextMutator(std::vector<std::string> seeds, TextSyntax syntax, std::uint64_t seed);

  // Input number `index` (independent of the order in which inputs are asked for): about 45% a
  // tree mutation (one to three changes), 40% a text mutation (one to four), 10% both, 5%
  // hostile throughout (random bytes, deep nesting, an empty or blank file, one huge line).
  std::string input(std::uint64_t index);

 private:
  std::string treeMutation(std::mt19937_64& rng, std::size_t seed, std::size_t edits);
  std::string textMutation(std::mt19937_64& rng, std::string text);
  std::string hostileFile(std::mt19937_64& rng);

  std::vector<std::string> seeds_;
  TextSyntax syntax_;
  std::uint64_t seed_;
  struct Trees;
  std::shared_ptr<const Trees> trees_;
};

// Pieces of hostile text for both syntaxes, shared by the generators and the fixed cases.
std::string hostileScalar(std::mt19937_64& rng, TextSyntax syntax);  // one token: huge, NaN, [], ...
std::string deepNesting(std::size_t depth, TextSyntax syntax);       // [[[[...]]]] or {"a": {...}}
std::string invalidUtf8(std::mt19937_64& rng);                       // overlong, surrogate, truncated, 0xFF

}  // namespace cobot::fuzz
