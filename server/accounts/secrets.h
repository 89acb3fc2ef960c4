// Passwords, PINs and tokens, with libsodium: argon2id hashes in the crypto_pwhash_str form
// (interactive limits: ~64 MiB and a few tens of milliseconds per hash here), random tokens in
// the fixed form of common/accounts.h, and the BLAKE2b hash of a token's secret half, which is
// all the database keeps of a token, compared in constant time.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace cobot::accounts {

// An argon2id string for `secret`. Throws std::runtime_error when libsodium cannot (memory).
std::string hashSecret(std::string_view secret);
// Whether `secret` matches `hash` (an argon2id string); false for an empty or malformed hash.
bool verifySecret(std::string_view hash, std::string_view secret);
// Spends the time one verifySecret takes, against a hash of nothing: a sign-in with an unknown
// name costs what one with a known name does, so timing does not tell which names exist.
void spendVerifyTime(std::string_view secret);

struct NewToken {
  std::string token;        // what the client gets, kTokenLength characters
  std::string selector;     // its public half, the session's key
  std::string secret_hash;  // secretHash() of its secret half
};
NewToken newToken();  // from randombytes

struct TokenParts {
  std::string selector;
  std::string secret;
};
// The halves of a token in the fixed form; nullopt for anything else.
std::optional<TokenParts> splitToken(std::string_view token);

std::string secretHash(std::string_view secret);  // 32 raw bytes
// Constant-time equality of two hashes (false when their sizes differ).
bool sameHash(std::string_view a, std::string_view b);

}  // namespace cobot::accounts
