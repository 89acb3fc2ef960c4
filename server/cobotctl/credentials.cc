#include "server/cobotctl/credentials.h"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

namespace cobot::cobotctl {
namespace {

std::string firstLine(std::istream& in) {
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

// A line typed at the terminal with echo off (restored afterwards).
std::optional<std::string> typed(const std::string& prompt) {
  const int fd = ::open("/dev/tty", O_RDWR | O_NOCTTY);
  if (fd < 0) return std::nullopt;
  termios before{};
  if (::tcgetattr(fd, &before) != 0) {
    ::close(fd);
    return std::nullopt;
  }
  termios quiet = before;
  quiet.c_lflag &= ~static_cast<tcflag_t>(ECHO);
  quiet.c_lflag |= ECHONL;
  (void)!::write(fd, prompt.data(), prompt.size());
  ::tcsetattr(fd, TCSAFLUSH, &quiet);
  std::string line;
  char c;
  while (::read(fd, &c, 1) == 1 && c != '\n') line.push_back(c);
  ::tcsetattr(fd, TCSAFLUSH, &before);
  ::close(fd);
  return line;
}

}  // namespace

std::filesystem::path configDir() {
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "cobot";
  if (const char* home = std::getenv("HOME"); home && *home) return std::filesystem::path(home) / ".config" / "cobot";
  throw CredentialError("neither XDG_CONFIG_HOME nor HOME is set: no folder for the sign-in token");
}

std::filesystem::path tokenFile(int domain) { return configDir() / ("token-domain-" + std::to_string(domain)); }

void saveToken(const std::filesystem::path& file, const StoredToken& token) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  ::chmod(file.parent_path().c_str(), 0700);
  const std::string text = nlohmann::json{{"token", token.token},
                                          {"user", token.user},
                                          {"administrator", token.administrator},
                                          {"expires", token.expires},
                                          {"domain", token.domain}}
                               .dump() +
                           "\n";
  // A new file, 0600 from the start, renamed over the old one: never readable by others.
  const std::filesystem::path temporary = file.string() + ".new";
  ::unlink(temporary.c_str());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_TRUNC, 0600);
  if (fd < 0) throw CredentialError("cannot write the token file " + temporary.string());
  const bool written =
      ::fchmod(fd, 0600) == 0 && ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ::close(fd);
  if (!written || std::rename(temporary.c_str(), file.c_str()) != 0) {
    ::unlink(temporary.c_str());
    throw CredentialError("cannot write the token file " + file.string());
  }
}

std::optional<StoredToken> loadToken(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  const auto j = nlohmann::json::parse(text.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("token"))
    throw CredentialError(file.string() + " is not a cobotctl token file: remove it and sign in again");
  return StoredToken{j.value("token", ""), j.value("user", ""), j.value("administrator", false),
                     j.value("expires", TimeMs{0}), j.value("domain", 0)};
}

void forgetToken(const std::filesystem::path& file) { ::unlink(file.c_str()); }

std::string readSecret(const std::string& prompt, const std::string& file, bool confirm) {
  if (file == "-") return firstLine(std::cin);
  if (!file.empty()) {
    std::ifstream in(file);
    if (!in) throw CredentialError("cannot read " + file);
    return firstLine(in);
  }
  const auto first = typed(prompt + ": ");
  if (!first) throw CredentialError("no terminal to type it at: give it in a file (\"-\": standard input)");
  if (confirm) {
    const auto again = typed(prompt + " again: ");
    if (!again || *again != *first) throw CredentialError("the two did not match");
  }
  return *first;
}

}  // namespace cobot::cobotctl
