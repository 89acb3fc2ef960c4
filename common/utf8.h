// Strict UTF-8 (RFC 3629), the form every text the fleet stores, sends or writes as JSON must
// have: no overlong encodings, no surrogates (U+D800..U+DFFF), nothing above U+10FFFF, no
// truncated sequence. This is exactly what nlohmann::json's writer accepts; a looser check let an
// owner name in that made every later `cobotctl tasks --json` fail.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace cobot {

// The byte offset of the first byte that breaks strict UTF-8, or nothing when `text` is valid.
std::optional<std::size_t> firstInvalidUtf8(std::string_view text);
inline bool isValidUtf8(std::string_view text) { return !firstInvalidUtf8(text); }

// "not valid UTF-8 at byte 3 (0xC0)", for reasons that name the problem.
std::string describeInvalidUtf8(std::string_view text, std::size_t at);

}  // namespace cobot
