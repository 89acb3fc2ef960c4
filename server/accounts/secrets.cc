#include "server/accounts/secrets.h"

#include "common/accounts.h"

#include <sodium.h>

#include <stdexcept>

namespace cobot::accounts {
namespace {

void init() {
  static const int ready = sodium_init();
  if (ready < 0) throw std::runtime_error("libsodium could not be initialized");
}

std::string hex(const unsigned char* data, std::size_t size) {
  std::string out(size * 2 + 1, '\0');
  sodium_bin2hex(out.data(), out.size(), data, size);
  out.pop_back();
  return out;
}

}  // namespace

std::string hashSecret(std::string_view secret) {
  init();
  char out[crypto_pwhash_STRBYTES];
  if (crypto_pwhash_str_alg(out, secret.data(), secret.size(), crypto_pwhash_OPSLIMIT_INTERACTIVE,
                            crypto_pwhash_MEMLIMIT_INTERACTIVE, crypto_pwhash_ALG_ARGON2ID13) != 0)
    throw std::runtime_error("argon2id: out of memory while hashing a password");
  return out;
}

bool verifySecret(std::string_view hash, std::string_view secret) {
  init();
  if (hash.empty() || hash.size() >= crypto_pwhash_STRBYTES || !hash.starts_with("$argon2id$")) return false;
  const std::string terminated(hash);  // crypto_pwhash_str_verify wants a C string
  return crypto_pwhash_str_verify(terminated.c_str(), secret.data(), secret.size()) == 0;
}

void spendVerifyTime(std::string_view secret) {
  static const std::string nothing = hashSecret("");
  verifySecret(nothing, secret);
}

NewToken newToken() {
  init();
  unsigned char selector[kTokenSelectorLength / 2];
  unsigned char secret[kTokenSecretLength / 2];
  randombytes_buf(selector, sizeof selector);
  randombytes_buf(secret, sizeof secret);
  NewToken t;
  t.selector = hex(selector, sizeof selector);
  const std::string secret_hex = hex(secret, sizeof secret);
  sodium_memzero(secret, sizeof secret);
  t.token = std::string(kTokenPrefix) + t.selector + "_" + secret_hex;
  t.secret_hash = secretHash(secret_hex);
  return t;
}

std::optional<TokenParts> splitToken(std::string_view token) {
  if (checkTokenForm("token", token)) return std::nullopt;
  const std::size_t split = kTokenPrefix.size() + kTokenSelectorLength;
  return TokenParts{std::string(token.substr(kTokenPrefix.size(), kTokenSelectorLength)),
                    std::string(token.substr(split + 1))};
}

std::string secretHash(std::string_view secret) {
  init();
  unsigned char out[crypto_generichash_BYTES];
  crypto_generichash(out, sizeof out, reinterpret_cast<const unsigned char*>(secret.data()), secret.size(), nullptr, 0);
  return std::string(reinterpret_cast<const char*>(out), sizeof out);
}

bool sameHash(std::string_view a, std::string_view b) {
  return a.size() == b.size() && sodium_memcmp(a.data(), b.data(), a.size()) == 0;
}

}  // namespace cobot::accounts
