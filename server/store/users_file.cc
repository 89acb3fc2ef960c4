#include "server/store/users_file.h"

#include "common/config.h"
#include "common/text.h"
#include "common/utf8.h"
#include "server/store/account_store.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>

namespace cobot::store {
namespace {

std::string readPasswordFile(const ConfigNode& entry, const std::filesystem::path& users_file) {
  std::filesystem::path file = entry.get<std::string>("password_file", "");
  if (file.is_relative()) file = users_file.parent_path() / file;
  std::ifstream in(file);
  std::string line;
  if (!in || !std::getline(in, line))
    throw ConfigError(entry.where("password_file") + ": cannot read the password file " + file.string());
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.empty())
    throw ConfigError(entry.where("password_file") + ": " + file.string() + " starts with an empty line");
  return line;
}

}  // namespace

std::vector<UserEntry> loadUsers(const std::filesystem::path& path) {
  const ConfigNode root = ConfigNode::load(path);
  std::vector<UserEntry> users;
  std::set<std::string> seen;  // lower-cased, as the database compares names
  for (const ConfigNode& entry : root.children("users")) {
    UserEntry e;
    User& user = e.user;
    user.name = entry.require<std::string>("name");
    user.email = entry.get<std::string>("email", "");
    const auto role_text = entry.get<std::string>("role", "user");
    if (user.name.empty()) throw ConfigError(entry.where("name") + ": empty name");
    // Names and addresses are stored and written as JSON: strict UTF-8 only.
    if (const auto bad = firstInvalidUtf8(user.name))
      throw ConfigError(entry.where("name") + ": name " + describeInvalidUtf8(user.name, *bad));
    if (const auto bad = firstInvalidUtf8(user.email))
      throw ConfigError(entry.where("email") + ": email " + describeInvalidUtf8(user.email, *bad));
    const auto at = user.email.find('@');
    if (at == std::string::npos || at == 0 || at + 1 == user.email.size())
      throw ConfigError(entry.where("email") + ": not an email address: '" + user.email + "'");
    const auto role = parseUserRole(role_text);
    if (!role)
      throw ConfigError(entry.where("role") + ": role must be 'user' or 'administrator', not '" + role_text + "'");
    user.role = *role;
    if (entry.has("password_file") && entry.has("password_hash"))
      throw ConfigError(entry.where("password_hash") + ": give password_file or password_hash, not both");
    if (entry.has("password_file")) e.password = readPasswordFile(entry, path);
    if (entry.has("password_hash")) {
      e.password_hash = entry.get<std::string>("password_hash", "");
      if (!e.password_hash.starts_with("$argon2id$"))
        throw ConfigError(entry.where("password_hash") +
                          ": not an argon2id hash (it starts with $argon2id$; "
                          "`cobotctl hash-password` prints one)");
    }
    if (!seen.insert(asciiLower(user.name)).second)
      throw ConfigError(entry.where("name") + ": user '" + user.name + "' is listed twice");
    users.push_back(std::move(e));
  }
  root.finish();
  return users;
}

std::size_t seedUsers(TaskStore& store, const std::filesystem::path& path, const PasswordHasher& hash) {
  const auto users = loadUsers(path);
  AccountStore accounts(store);
  store.transaction([&] {
    for (const auto& e : users) {
      store.upsertUser(e.user);
      if (!e.password && e.password_hash.empty()) continue;
      const auto account = accounts.find(e.user.name);
      if (account && !account->password_hash.empty()) continue;  // seeded before, or changed since
      accounts.setPasswordHash(e.user.name, e.password ? hash(*e.password) : e.password_hash);
    }
  });
  return users.size();
}

}  // namespace cobot::store
