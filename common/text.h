// Small text helpers used across the project: ASCII case folding (names, ids, place names and
// keywords are compared without case; bytes outside ASCII are left as they are).
#pragma once

#include <algorithm>
#include <string>
#include <string_view>

namespace cobot {

inline char asciiLower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

inline std::string asciiLower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = asciiLower(c);
  return out;
}

inline bool equalsIgnoringAsciiCase(std::string_view a, std::string_view b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](char x, char y) { return asciiLower(x) == asciiLower(y); });
}

}  // namespace cobot
