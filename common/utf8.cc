#include "common/utf8.h"

#include <cstdio>

namespace cobot {

std::optional<std::size_t> firstInvalidUtf8(std::string_view s) {
  std::size_t i = 0;
  const std::size_t n = s.size();
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const auto continuation = [&](std::size_t k) { return k < n && (byte(k) & 0xC0) == 0x80; };
  while (i < n) {
    const unsigned char c = byte(i);
    if (c < 0x80) {
      ++i;
      continue;
    }
    // The second byte's range is where overlong forms, surrogates and > U+10FFFF are cut off
    // (RFC 3629, section 4).
    unsigned char lo = 0x80, hi = 0xBF;
    std::size_t extra = 0;
    if (c >= 0xC2 && c <= 0xDF) {
      extra = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      extra = 2;
      if (c == 0xE0) lo = 0xA0;  // overlong below U+0800
      if (c == 0xED) hi = 0x9F;  // surrogates U+D800..U+DFFF
    } else if (c >= 0xF0 && c <= 0xF4) {
      extra = 3;
      if (c == 0xF0) lo = 0x90;  // overlong below U+10000
      if (c == 0xF4) hi = 0x8F;  // above U+10FFFF
    } else {
      return i;  // a continuation byte first, C0/C1 (overlong ASCII), or F5..FF
    }
    if (i + 1 >= n || byte(i + 1) < lo || byte(i + 1) > hi) return i;
    for (std::size_t k = 2; k <= extra; ++k)
      if (!continuation(i + k)) return i;
    i += extra + 1;
  }
  return std::nullopt;
}

std::string describeInvalidUtf8(std::string_view text, std::size_t at) {
  char hex[8] = "";
  if (at < text.size()) std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[at]));
  return "not valid UTF-8 at byte " + std::to_string(at) + (at < text.size() ? " (" + std::string(hex) + ")" : "");
}

}  // namespace cobot
