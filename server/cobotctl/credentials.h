// cobotctl's sign-in on this machine: the token file it keeps per DDS domain in the user's config
// folder ($XDG_CONFIG_HOME/cobot, else ~/.config/cobot), created 0600 in a 0700 folder, and
// reading passwords and PINs: from a file's first line ("-": standard input), else from the
// terminal without echo. No middleware: tested on its own.
#pragma once

#include "common/time.h"

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace cobot::cobotctl {

struct StoredToken {
  std::string token;
  std::string user;
  bool administrator = false;
  TimeMs expires = 0;
  int domain = 0;
  bool operator==(const StoredToken&) const = default;
};

class CredentialError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::filesystem::path configDir();
std::filesystem::path tokenFile(int domain);  // configDir() / "token-domain-<N>"

// Writes the file with mode 0600 (its folder 0700), replacing one that was there. Throws
// CredentialError naming the file when it cannot.
void saveToken(const std::filesystem::path& file, const StoredToken& token);
// nullopt when there is none; throws CredentialError for a file that is not one of ours.
std::optional<StoredToken> loadToken(const std::filesystem::path& file);
void forgetToken(const std::filesystem::path& file);

// A secret: the first line of `file` ("-": a line of standard input) when one is given, else
// typed at the terminal without echo after `prompt` (twice when `confirm`, which must match).
// Throws CredentialError when there is no terminal and no file, a file cannot be read, or the
// two typed differ.
std::string readSecret(const std::string& prompt, const std::string& file, bool confirm = false);

}  // namespace cobot::cobotctl
