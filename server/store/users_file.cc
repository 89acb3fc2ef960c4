#include "server/store/users_file.h"

#include "common/config.h"
#include "common/utf8.h"

#include <algorithm>
#include <cctype>
#include <set>

namespace cobot {

std::vector<User> loadUsers(const std::filesystem::path& path) {
  const ConfigNode root = ConfigNode::load(path);
  std::vector<User> users;
  std::set<std::string> seen;  // lower-cased, as the database compares names
  for (const ConfigNode& entry : root.children("users")) {
    User user;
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
      throw ConfigError(entry.where("role") + ": role must be 'user' or 'administrator', not '" +
                        role_text + "'");
    user.role = *role;
    std::string folded = user.name;
    std::transform(folded.begin(), folded.end(), folded.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (!seen.insert(folded).second)
      throw ConfigError(entry.where("name") + ": user '" + user.name + "' is listed twice");
    users.push_back(std::move(user));
  }
  root.finish();
  return users;
}

std::size_t seedUsers(TaskStore& store, const std::filesystem::path& path) {
  const auto users = loadUsers(path);
  store.transaction([&] {
    for (const auto& user : users) store.upsertUser(user);
  });
  return users.size();
}

}  // namespace cobot
