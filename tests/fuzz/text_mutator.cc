#include "tests/fuzz/text_mutator.h"

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>
#include <optional>
#include <sstream>

namespace cobot::fuzz {
namespace {

using Rng = std::mt19937_64;
using nlohmann::json;

std::uint64_t below(Rng& rng, std::uint64_t n) { return n == 0 ? 0 : rng() % n; }
bool chance(Rng& rng, double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; }

template <typename T>
const T& oneOf(Rng& rng, const std::vector<T>& items) {
  return items[below(rng, items.size())];
}

std::string randomBytes(Rng& rng, std::size_t n) {
  std::string out(n, '\0');
  for (auto& c : out) c = static_cast<char>(below(rng, 256));
  return out;
}

// Around the sizes the loaders' limits sit at (64, 256, 4096), or far beyond.
std::size_t longLength(Rng& rng) {
  // yaml-cpp takes about a millisecond per 10 kB of one scalar: the longest ones are rare.
  static const std::vector<std::size_t> sizes{63, 64, 65, 255, 256, 257, 1000, 4096, 4097};
  const double roll = std::uniform_real_distribution<double>(0, 1)(rng);
  return roll < 0.01 ? 100'000 : roll < 0.06 ? 20'000 : oneOf(rng, sizes);
}

std::string longText(Rng& rng) {
  const std::size_t n = longLength(rng);
  if (chance(rng, 0.5)) return std::string(n, static_cast<char>('a' + below(rng, 26)));
  std::string out;
  while (out.size() < n) out += "w\xc3\xa9rd ";  // valid UTF-8, two bytes for one letter
  return out.substr(0, n);
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string joinLines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// ---- tree mutations ---------------------------------------------------------------------------

enum class Edit { Replace, Delete, Duplicate, Rename, Wrap, AddKey };

YAML::Node hostileYamlNode(Rng& rng) {
  switch (below(rng, 6)) {
    case 0: return YAML::Node(longText(rng));
    case 1: return YAML::Node(invalidUtf8(rng));
    case 2: try { return YAML::Load(deepNesting(1 + below(rng, 3000), TextSyntax::Yaml));
      } catch (const YAML::Exception&) {
        return YAML::Node(YAML::NodeType::Sequence);
      }
    default: {
      const std::string token = hostileScalar(rng, TextSyntax::Yaml);
      try {
        return YAML::Load(token);  // its own type: a number, NaN, a list, a map, null
      } catch (const YAML::Exception&) {
        return YAML::Node(token);
      }
    }
  }
}

YAML::Node hostileYamlKey(Rng& rng) {
  switch (below(rng, 5)) {
    case 0: {
      YAML::Node seq(YAML::NodeType::Sequence);
      seq.push_back("a");
      seq.push_back(1);
      return seq;
    }
    case 1: {
      YAML::Node map(YAML::NodeType::Map);
      map["k"] = "v";
      return map;
    }
    case 2: return YAML::Node(invalidUtf8(rng));
    case 3: return YAML::Node(longText(rng));
    default: return YAML::Node(oneOf(rng, std::vector<std::string>{"unknown", "", "id ", "ID", "x", "~", "<<"}));
  }
}

class YamlTree {
 public:
  YamlTree(Rng& rng, std::size_t target) : rng_(rng), target_(target) {}

  YAML::Node rebuild(const YAML::Node& n) {
    if (n.IsSequence()) {
      YAML::Node out(YAML::NodeType::Sequence);
      for (const auto& child : n) {
        if (next_++ != target_) {
          out.push_back(rebuild(child));
          continue;
        }
        switch (edit()) {
          case Edit::Delete: break;
          case Edit::Duplicate: {
            const auto c = rebuild(child);
            for (std::size_t k = 0, copies = chance(rng_, 0.8) ? 2 : 50; k < copies; ++k) out.push_back(YAML::Clone(c));
            break;
          }
          case Edit::Wrap: {
            YAML::Node wrap(YAML::NodeType::Sequence);
            wrap.push_back(rebuild(child));
            out.push_back(wrap);
            break;
          }
          default: out.push_back(hostileYamlNode(rng_));
        }
      }
      return out;
    }
    if (n.IsMap()) {
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& kv : n) {
        if (next_++ != target_) {
          out.force_insert(YAML::Clone(kv.first), rebuild(kv.second));
          continue;
        }
        switch (edit()) {
          case Edit::Delete: break;
          case Edit::Duplicate:  // the same key twice (yaml-cpp keeps both)
            out.force_insert(YAML::Clone(kv.first), rebuild(kv.second));
            out.force_insert(YAML::Clone(kv.first), hostileYamlNode(rng_));
            break;
          case Edit::Rename: out.force_insert(hostileYamlKey(rng_), rebuild(kv.second)); break;
          case Edit::Wrap: {
            YAML::Node wrap(YAML::NodeType::Map);
            wrap[YAML::Clone(kv.first)] = rebuild(kv.second);
            out.force_insert(YAML::Clone(kv.first), wrap);
            break;
          }
          case Edit::AddKey:
            out.force_insert(YAML::Clone(kv.first), rebuild(kv.second));
            out.force_insert(hostileYamlKey(rng_), hostileYamlNode(rng_));
            break;
          case Edit::Replace: out.force_insert(YAML::Clone(kv.first), hostileYamlNode(rng_)); break;
        }
      }
      return out;
    }
    return YAML::Clone(n);
  }

  static std::size_t count(const YAML::Node& n) {
    std::size_t total = 1;
    if (n.IsSequence()) {
      for (const auto& c : n) total += count(c);
    } else if (n.IsMap()) {
      for (const auto& kv : n) total += count(kv.second);
    }
    return total;
  }

 private:
  Edit edit() { return static_cast<Edit>(below(rng_, 6)); }
  Rng& rng_;
  std::size_t target_;
  std::size_t next_ = 1;  // the root is 0
};

json hostileJson(Rng& rng) {
  switch (below(rng, 16)) {
    case 0: return std::numeric_limits<std::int64_t>::min();
    case 1: return std::numeric_limits<std::int64_t>::max();
    case 2: return std::numeric_limits<std::uint64_t>::max();
    case 3: return 1e308;
    case 4: return -1e308;
    case 5: return 0.5;
    case 6: return -1;
    case 7: return 0;
    case 8: return "";
    case 9: return longText(rng);
    case 10: return nullptr;
    case 11: return true;
    case 12: return json::array();
    case 13: return json::object();
    case 14: return json::parse(deepNesting(1 + below(rng, 2000), TextSyntax::Json));
    default: return json::array({1, "a", nullptr});
  }
}

class JsonTree {
 public:
  JsonTree(Rng& rng, std::size_t target) : rng_(rng), target_(target) {}

  json rebuild(const json& n) {
    if (n.is_array()) {
      json out = json::array();
      for (const auto& child : n) {
        if (next_++ != target_) {
          out.push_back(rebuild(child));
          continue;
        }
        switch (static_cast<Edit>(below(rng_, 6))) {
          case Edit::Delete: break;
          case Edit::Duplicate:
            for (std::size_t k = 0, copies = chance(rng_, 0.8) ? 2 : 50; k < copies; ++k) out.push_back(rebuild(child));
            break;
          case Edit::Wrap: out.push_back(json::array({rebuild(child)})); break;
          default: out.push_back(hostileJson(rng_));
        }
      }
      return out;
    }
    if (n.is_object()) {
      json out = json::object();
      for (const auto& [key, value] : n.items()) {
        if (next_++ != target_) {
          out[key] = rebuild(value);
          continue;
        }
        switch (static_cast<Edit>(below(rng_, 6))) {
          case Edit::Delete: break;
          case Edit::Rename:
            out[oneOf(rng_, std::vector<std::string>{"unknown", "", "ID", key + " "})] = rebuild(value);
            break;
          case Edit::Wrap: out[key] = json::object({{key, rebuild(value)}}); break;
          case Edit::AddKey:
            out[key] = rebuild(value);
            out["fuzz_" + std::to_string(below(rng_, 100))] = hostileJson(rng_);
            break;
          default: out[key] = hostileJson(rng_);
        }
      }
      return out;
    }
    return n;
  }

  static std::size_t count(const json& n) {
    std::size_t total = 1;
    if (n.is_structured())
      for (const auto& c : n) total += count(c);
    return total;
  }

 private:
  Rng& rng_;
  std::size_t target_;
  std::size_t next_ = 1;
};

}  // namespace

std::string hostileScalar(Rng& rng, TextSyntax syntax) {
  static const std::vector<std::string> common{"1e308",
                                               "-1e308",
                                               "1e309",
                                               "-1e309",
                                               "1e-400",
                                               "9223372036854775807",
                                               "9223372036854775808",
                                               "-9223372036854775808",
                                               "-9223372036854775809",
                                               "18446744073709551615",
                                               "18446744073709551616",
                                               "340282366920938463463374607431768211456",
                                               "2147483648",
                                               "-2147483649",
                                               "4294967296",
                                               "0",
                                               "-0",
                                               "-1",
                                               "0.5",
                                               "1.0000000000000002",
                                               "1e3",
                                               "[]",
                                               "{}",
                                               "[1, 2, 3]",
                                               "null",
                                               "true",
                                               "false",
                                               "\"\"",
                                               "\"x\"",
                                               "\"\\u0000\"",
                                               "\"\\ud800\"",
                                               "\"\\uffff\"",
                                               "01",
                                               "0x10",
                                               "1_000",
                                               "+1",
                                               "1e",
                                               "."};
  static const std::vector<std::string> yaml{".nan",
                                             ".NaN",
                                             ".inf",
                                             "-.inf",
                                             "+.inf",
                                             "nan",
                                             "inf",
                                             "-inf",
                                             "NaN",
                                             "Infinity",
                                             "~",
                                             "''",
                                             "yes",
                                             "no",
                                             "on",
                                             "off",
                                             "Null",
                                             "{a: 1}",
                                             "{a: [1, {b: 2}]}",
                                             "[[], [[]]]",
                                             "!!binary AAAA",
                                             "!!int x",
                                             "!!float .nan",
                                             "!<tag:yaml.org,2002:str> 1",
                                             "&anchor x",
                                             "*undefined",
                                             "\"\\xff\\x00\"",
                                             "|\n  block",
                                             ">-\n  folded",
                                             "? a\n  : b",
                                             "- a\n- b",
                                             "0o17",
                                             "0b101",
                                             "12:30:00",
                                             "2001-12-14t21:59:43.10-05:00",
                                             "'it''s'",
                                             "\"\\N\\_\\L\\P\"",
                                             "@x",
                                             "`x",
                                             "%x"};
  static const std::vector<std::string> json{"NaN",
                                             "Infinity",
                                             "-Infinity",
                                             "1e400",
                                             "-1e400",
                                             "1E+400",
                                             "123456789012345678901234567890",
                                             "-123456789012345678901234567890",
                                             "0.1e-400",
                                             "1.",
                                             ".5",
                                             "--1",
                                             "\"\\ud83d\"",
                                             "\"\\udc00\\ud800\""};
  const auto& own = syntax == TextSyntax::Yaml ? yaml : json;
  return chance(rng, 0.5) ? oneOf(rng, common) : oneOf(rng, own);
}

std::string deepNesting(std::size_t depth, TextSyntax syntax) {
  if (syntax == TextSyntax::Json) {
    std::string out;
    for (std::size_t i = 0; i < depth; ++i) out += depth % 2 ? "{\"a\":" : "[";
    out += "1";
    for (std::size_t i = 0; i < depth; ++i) out += depth % 2 ? "}" : "]";
    return out;
  }
  return std::string(depth, '[') + std::string(depth, ']');
}

std::string invalidUtf8(Rng& rng) {
  static const std::vector<std::string> bad{"\xff",
                                            "\xfe\xff",
                                            "\xc0\xaf",
                                            "\xc1\xbf",
                                            "\xe0\x80\xaf",
                                            "\xed\xa0\x80",
                                            "\xed\xbf\xbf",
                                            "\xf4\x90\x80\x80",
                                            "\xf8\x88\x80\x80\x80",
                                            "\xc3",
                                            "\xe2\x82",
                                            "\x80",
                                            "\xf0\x9f\x98",
                                            std::string("a\0b", 3),
                                            "\x01\x02\x1b[31m",
                                            "\x7f",
                                            "\xef\xbb\xbf",
                                            "\xe2\x80\xae"};
  std::string out = "name" + oneOf(rng, bad);
  if (chance(rng, 0.3)) out += oneOf(rng, bad) + "tail";
  return out;
}

// The seeds parsed once: a tree mutation starts from a copy.
struct TextMutator::Trees {
  std::vector<std::optional<YAML::Node>> yaml_roots;
  std::vector<std::optional<json>> json_roots;
};

TextMutator::TextMutator(std::vector<std::string> seeds, TextSyntax syntax, std::uint64_t seed)
    : seeds_(std::move(seeds)), syntax_(syntax), seed_(seed) {
  auto trees = std::make_shared<Trees>();
  for (const auto& text : seeds_) {
    if (syntax_ == TextSyntax::Plain) continue;
    if (syntax_ == TextSyntax::Json) {
      auto root = json::parse(text, nullptr, false);
      trees->json_roots.push_back(root.is_discarded() ? std::nullopt : std::optional<json>(std::move(root)));
      continue;
    }
    try {
      trees->yaml_roots.push_back(YAML::Load(text));
    } catch (const YAML::Exception&) {
      trees->yaml_roots.push_back(std::nullopt);
    }
  }
  trees_ = std::move(trees);
}

std::string TextMutator::input(std::uint64_t index) {
  std::seed_seq seq{seed_, index, std::uint64_t{0x5eedf11e}};
  Rng rng(seq);
  const std::size_t base = below(rng, seeds_.size());
  const auto roll = below(rng, 100);
  if (roll < 5) return hostileFile(rng);
  const bool tree = roll < 60 && syntax_ != TextSyntax::Plain;
  std::string text = tree ? treeMutation(rng, base, 1 + below(rng, 3)) : seeds_[base];
  // Inputs stay below about a megabyte: bigger ones test the parser's speed, not the loader.
  constexpr std::size_t kLarge = 1'000'000;
  if (roll >= 50 || !tree) {
    for (std::size_t k = 0, n = 1 + below(rng, 4); k < n && text.size() < kLarge; ++k)
      text = textMutation(rng, std::move(text));
  }
  if (text.size() > 2 * kLarge) text.resize(kLarge);
  return text;
}

std::string TextMutator::treeMutation(Rng& rng, std::size_t base, std::size_t edits) {
  if (syntax_ == TextSyntax::Json) {
    if (!trees_->json_roots[base]) return textMutation(rng, seeds_[base]);
    json root = *trees_->json_roots[base];
    for (std::size_t k = 0; k < edits; ++k) {
      const std::size_t target = below(rng, JsonTree::count(root));
      JsonTree tree(rng, target);
      root = target == 0 ? hostileJson(rng) : tree.rebuild(root);
    }
    return root.dump(chance(rng, 0.5) ? 2 : -1, ' ', false, json::error_handler_t::replace);
  }
  if (!trees_->yaml_roots[base]) return textMutation(rng, seeds_[base]);
  // rebuild() copies, and reset() rebinds the handle (operator= would write into the seed).
  YAML::Node root = *trees_->yaml_roots[base];
  for (std::size_t k = 0; k < edits; ++k) {
    const std::size_t target = below(rng, YamlTree::count(root));
    YamlTree tree(rng, target);
    root.reset(target == 0 ? hostileYamlNode(rng) : tree.rebuild(root));
  }
  YAML::Emitter emitter;
  emitter << root;
  if (!emitter.good()) return textMutation(rng, seeds_[base]);
  return std::string(emitter.c_str(), emitter.size()) + "\n";
}

std::string TextMutator::textMutation(Rng& rng, std::string text) {
  auto lines = splitLines(text);
  const auto line = [&]() -> std::size_t { return below(rng, lines.size()); };
  switch (below(rng, 13)) {
    case 0:  // byte flips
      for (std::size_t k = 0, n = 1 + below(rng, 8); k < n && !text.empty(); ++k)
        text[below(rng, text.size())] = static_cast<char>(below(rng, 256));
      return text;
    case 1:  // truncation
      return text.substr(0, below(rng, text.size() + 1));
    case 2:  // a line duplicated (in place or elsewhere)
      if (!lines.empty()) {
        const auto from = line();
        const auto copy = lines[from];
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(chance(rng, 0.5) ? from : line()), copy);
      }
      return joinLines(lines);
    case 3:  // lines deleted
      for (std::size_t k = 0, n = 1 + below(rng, 3); k < n && !lines.empty(); ++k)
        lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(line()));
      return joinLines(lines);
    case 4:  // two lines swapped
      if (!lines.empty()) std::swap(lines[line()], lines[line()]);
      return joinLines(lines);
    case 5:  // a line re-indented
      if (!lines.empty()) {
        auto& l = lines[line()];
        switch (below(rng, 3)) {
          case 0: l = std::string(1 + below(rng, 4), ' ') + l; break;
          case 1: l = "\t" + l; break;
          default: l.erase(0, l.find_first_not_of(' '));
        }
      }
      return joinLines(lines);
    case 6: {  // a value replaced by a hostile token
      if (lines.empty()) return text;
      auto& l = lines[line()];
      const auto colon = l.find(syntax_ == TextSyntax::Yaml ? ": " : ":");
      const std::string token = hostileScalar(rng, syntax_);
      if (colon != std::string::npos) {
        const auto end = syntax_ == TextSyntax::Json ? l.find_first_of(",}]", colon) : std::string::npos;
        l = l.substr(0, colon + (syntax_ == TextSyntax::Yaml ? 2 : 1)) + token +
            (end == std::string::npos ? "" : l.substr(end));
      } else {
        const auto at = l.find_first_of("0123456789");
        if (at != std::string::npos)
          l = l.substr(0, at) + token +
              l.substr(l.find_first_not_of("0123456789.-e", at) == std::string::npos
                           ? l.size()
                           : l.find_first_not_of("0123456789.-e", at));
      }
      return joinLines(lines);
    }
    case 7: {  // a hostile line inserted
      static const std::vector<std::string> yaml{"unknown_key: 1",
                                                 "? [a, b]\n: 1",
                                                 "[k]: v",
                                                 "{k: v}: 1",
                                                 "<<: *x",
                                                 "---",
                                                 "...",
                                                 "%YAML 1.2",
                                                 "&a",
                                                 "!!binary",
                                                 "- ",
                                                 "-",
                                                 ":",
                                                 "? ",
                                                 "x: &a [*a]",
                                                 "a: *a",
                                                 "\t",
                                                 "#",
                                                 "key: value: other",
                                                 "  - [1, 2",
                                                 "\"unterminated",
                                                 "'",
                                                 "|",
                                                 "x: !!python/object:os.system 1"};
      static const std::vector<std::string> json{",",  "{",  "}",     "[",    "]", "\"k\": 1,",
                                                 "\"", "//", "/* */", "null", ":", "\"a\":"};
      const auto& pool = syntax_ == TextSyntax::Yaml ? yaml : json;
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(lines.empty() ? 0 : line()), oneOf(rng, pool));
      return joinLines(lines);
    }
    case 8:  // a very long string spliced in
      text.insert(below(rng, text.size() + 1), longText(rng));
      return text;
    case 9:  // invalid UTF-8, control characters, NUL
      text.insert(below(rng, text.size() + 1), invalidUtf8(rng));
      return text;
    case 10:  // deep nesting spliced in
      text.insert(below(rng, text.size() + 1), deepNesting(1 + below(rng, 5000), syntax_));
      return text;
    case 11: {  // a block of lines repeated many times
      if (lines.empty()) return text;
      const auto from = line();
      const auto to = std::min(lines.size(), from + 1 + below(rng, 4));
      const std::vector<std::string> block(lines.begin() + static_cast<std::ptrdiff_t>(from),
                                           lines.begin() + static_cast<std::ptrdiff_t>(to));
      std::size_t bytes = 1;
      for (const auto& l : block) bytes += l.size() + 1;
      for (std::size_t k = 0, n = std::min<std::size_t>(10 + below(rng, 1000), 50'000 / bytes); k < n; ++k)
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(to), block.begin(), block.end());
      return joinLines(lines);
    }
    default: {  // byte order mark, CR LF line ends, or random bytes appended
      switch (below(rng, 3)) {
        case 0: return "\xef\xbb\xbf" + text;
        case 1: {
          std::string out;
          for (const auto& l : lines) out += l + "\r\n";
          return out;
        }
        default: return text + randomBytes(rng, below(rng, 64));
      }
    }
  }
}

std::string TextMutator::hostileFile(Rng& rng) {
  switch (below(rng, 10)) {
    case 0: return "";
    case 1:
      return oneOf(
          rng, std::vector<std::string>{" ", "\n\n", "\t\n", "\xef\xbb\xbf", std::string(1, '\0'), "#", "---", "..."});
    case 2: return randomBytes(rng, below(rng, 4096));
    case 3:
      return deepNesting(1 + below(rng, syntax_ == TextSyntax::Json ? 100'000 : 10'000),
                         syntax_);  // yaml-cpp stops at 2000
    case 4: return std::string(chance(rng, 0.1) ? 100'000 : 20'000, 'x');
    case 5: return hostileScalar(rng, syntax_);
    case 6: {
      std::string out;
      for (std::size_t k = 0, n = below(rng, 20'000); k < n; ++k) out += "- a\n";
      return out;
    }
    case 7: return syntax_ == TextSyntax::Yaml ? "a: &x [*x]\n" : "{\"a\": [] , \"a\": {}}";
    case 8: {  // block nesting: each level indented one more
      std::string out;
      for (std::size_t k = 0, n = below(rng, 600); k < n; ++k) out += std::string(k, ' ') + "a:\n";
      return out;
    }
    default: return invalidUtf8(rng);
  }
}

}  // namespace cobot::fuzz
