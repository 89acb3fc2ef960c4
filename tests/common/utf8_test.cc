// Strict UTF-8: each form the old check let through (overlong encodings, surrogates, code points
// above U+10FFFF) is refused at the byte where it starts, and on seeded random byte strings the
// check agrees exactly with nlohmann::json's writer, which is what `cobotctl tasks --json` uses.
#include "common/utf8.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <random>

namespace cobot {
namespace {

TEST(Utf8, TakesWellFormedTextOfEveryLength) {
  for (const std::string ok :
       {"", "Ann", "Zo\xC3\xAB", "\xE5\xB1\xB1\xE7\x94\xB0", "\xF0\x9F\xA4\x96", "\xC2\x80", "\xDF\xBF", "\xE0\xA0\x80",
        "\xED\x9F\xBF", "\xEE\x80\x80", "\xEF\xBF\xBF", "\xF0\x90\x80\x80", "\xF4\x8F\xBF\xBF"})
    EXPECT_TRUE(isValidUtf8(ok)) << ::testing::PrintToString(ok);
}

TEST(Utf8, RefusesEachIllFormedFormWhereItStarts) {
  const std::vector<std::pair<std::string, std::string>> bad{
      {"overlong '/' in two bytes", "ab\xC0\xAF"},
      {"overlong in two bytes (C1)", "ab\xC1\xBF"},
      {"overlong '/' in three bytes", "ab\xE0\x80\xAF"},
      {"overlong U+07FF in three bytes", "ab\xE0\x9F\xBF"},
      {"overlong '/' in four bytes", "ab\xF0\x80\x80\xAF"},
      {"overlong U+FFFF in four bytes", "ab\xF0\x8F\xBF\xBF"},
      {"high surrogate U+D800", "ab\xED\xA0\x80"},
      {"low surrogate U+DFFF", "ab\xED\xBF\xBF"},
      {"U+110000", "ab\xF4\x90\x80\x80"},
      {"lead byte F5", "ab\xF5\x80\x80\x80"},
      {"lead byte FF", "ab\xFF"},
      {"stray continuation byte", "ab\x80"},
      {"truncated two-byte form", "ab\xC3"},
      {"truncated three-byte form", "ab\xE2\x82"},
      {"truncated four-byte form", "ab\xF0\x9F\xA4"},
      {"a continuation byte missing inside", "ab\xE2\x28\xA1"},
  };
  for (const auto& [what, text] : bad) {
    EXPECT_EQ(firstInvalidUtf8(text), std::optional<std::size_t>(2)) << what;
    EXPECT_EQ(describeInvalidUtf8(text, 2).rfind("not valid UTF-8 at byte 2 (0x", 0), 0u) << what;
    EXPECT_THROW(nlohmann::json(text).dump(), nlohmann::json::type_error) << what << ": the JSON writer takes it";
  }
}

TEST(Utf8, AgreesWithTheJsonWriterOnRandomBytes) {
  constexpr std::uint64_t kSeed = 20261221;
  std::mt19937_64 rng(kSeed);
  // Bytes drawn mostly from the interesting ranges: lead bytes, continuation bytes and ASCII.
  const std::vector<unsigned char> pool{0x41, 0x7F, 0x80, 0x8F, 0x90, 0x9F, 0xA0, 0xBF, 0xC0, 0xC1,
                                        0xC2, 0xDF, 0xE0, 0xED, 0xEF, 0xF0, 0xF4, 0xF5, 0xFF};
  int valid = 0;
  for (int i = 0; i < 20'000; ++i) {
    std::string s(rng() % 8, '\0');
    for (auto& c : s) c = static_cast<char>(rng() % 3 == 0 ? rng() % 256 : pool[rng() % pool.size()]);
    bool writer_takes = true;
    try {
      (void)nlohmann::json(s).dump();
    } catch (const nlohmann::json::type_error&) {
      writer_takes = false;
    }
    ASSERT_EQ(isValidUtf8(s), writer_takes) << "seed " << kSeed << ", string " << ::testing::PrintToString(s);
    valid += writer_takes;
  }
  EXPECT_GT(valid, 1000);  // both answers were exercised
  EXPECT_LT(valid, 19'000);
}

}  // namespace
}  // namespace cobot
