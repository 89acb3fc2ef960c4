// The one way tests (and benchmarks) get accounts on a real cobot-server: a users file with a
// password file per user, written into a folder of the test's; the server flag that seeds it;
// the flags (or environment) that sign a cobotctl run in; and signing a FleetClient in.
// Every set has kTestAdmin, an administrator who may book for anyone.
#pragma once

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace cobot::testing {

struct TestUser {
  std::string name;
  std::string email;
  bool administrator = false;
  std::string password;  // at least 8 bytes
};

inline const TestUser kTestAdmin{"Test Admin", "admin@example.org", true, "test-admin-password"};

class TestAccounts {
 public:
  // Writes `dir`/users.yaml and `dir`/<n>.password for kTestAdmin and `users`.
  explicit TestAccounts(std::filesystem::path dir, std::vector<TestUser> users = {}) : dir_(std::move(dir)) {
    users_.push_back(kTestAdmin);
    users_.insert(users_.end(), users.begin(), users.end());
    std::filesystem::create_directories(dir_);
    std::ofstream yaml(usersFile());
    yaml << "users:\n";
    for (std::size_t i = 0; i < users_.size(); ++i) {
      const auto& u = users_[i];
      const std::string file = std::to_string(i) + ".password";
      std::ofstream(dir_ / file) << u.password << "\n";
      yaml << "  - name: \"" << u.name << "\"\n    email: " << u.email
           << "\n    role: " << (u.administrator ? "administrator" : "user") << "\n    password_file: " << file << "\n";
    }
  }

  std::filesystem::path usersFile() const { return dir_ / "users.yaml"; }
  std::filesystem::path passwordFile(const std::string& name = kTestAdmin.name) const {
    for (std::size_t i = 0; i < users_.size(); ++i)
      if (users_[i].name == name) return dir_ / (std::to_string(i) + ".password");
    throw std::invalid_argument("no test user '" + name + "'");
  }
  const std::string& password(const std::string& name = kTestAdmin.name) const {
    for (const auto& u : users_)
      if (u.name == name) return u.password;
    throw std::invalid_argument("no test user '" + name + "'");
  }

  // cobot-server's flags that seed the users.
  std::vector<std::string> serverArgs() const { return {"--users", usersFile().string()}; }
  // cobotctl's (and cobot-sim's) flags that sign one run in as `name`.
  std::vector<std::string> signInArgs(const std::string& name = kTestAdmin.name) const {
    return {"--user", name, "--password-file", passwordFile(name).string()};
  }
  // The same as a shell command line fragment.
  std::string signInFlags(const std::string& name = kTestAdmin.name) const {
    return "--user '" + name + "' --password-file '" + passwordFile(name).string() + "'";
  }
  // Child processes started from now on (cobotctl, cobot-sim) sign in as `name` by default
  // (COBOT_USER, COBOT_PASSWORD_FILE); explicit flags still win.
  void signInChildrenAs(const std::string& name = kTestAdmin.name) const {
    ::setenv("COBOT_USER", name.c_str(), 1);
    ::setenv("COBOT_PASSWORD_FILE", passwordFile(name).c_str(), 1);
  }

  // Signs a FleetClient in as `name`; false when it was refused or never answered within
  // `limit`. One request: the client sends it again (same id) until answered, which the server
  // answers once -- a new request per try would queue a password hash per try on a slow machine.
  template <typename Client>
  bool signIn(Client& client, const std::string& name = kTestAdmin.name,
              std::chrono::milliseconds limit = std::chrono::seconds(60)) const {
    const auto reply = client.login(name, password(name), limit);
    return reply && !reply->token.empty();
  }

 private:
  std::filesystem::path dir_;
  std::vector<TestUser> users_;
};

}  // namespace cobot::testing
