// The users file: the people the server knows at start (name, email, role) and, for those who
// sign in, how their first password is given, read from YAML
//
//   users:
//     - name: Alice Smith
//       email: alice@example.org
//       role: administrator        # or "user" (the default)
//       password_file: alice.pw    # the password, the file's first line; relative to this file
//     - name: Bob Jones
//       email: bob@example.org
//       password_hash: "$argon2id$v=19$m=65536,t=2,p=1$..."   # `cobotctl hash-password` prints one
//
// and written into the task database. A user with neither key cannot sign in until an
// administrator sets a password (`cobotctl users passwd NAME`). The file seeds: a password from
// it is set only for an account that has none yet, so one changed later survives a restart;
// email and role are the file's on every start.
#pragma once

#include "server/store/task_store.h"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cobot::store {

struct UserEntry {
  User user;
  std::optional<std::string> password;  // from password_file
  std::string password_hash;            // from password_hash
};

// Throws ConfigError naming the file and entry on a missing name, an implausible email, an
// unknown role or key, a name given twice (ignoring case), both password keys, a password file
// that cannot be read or holds an empty line, or a hash that is not an argon2id string.
std::vector<UserEntry> loadUsers(const std::filesystem::path& path);

// Turns a password into the hash stored for it (server/accounts' argon2id).
using PasswordHasher = std::function<std::string(std::string_view password)>;

// loadUsers() then upserts every user in one transaction and gives each one that has no
// password yet the file's (hashed by `hash`); returns how many users the file lists.
std::size_t seedUsers(TaskStore& store, const std::filesystem::path& path, const PasswordHasher& hash);

}  // namespace cobot::store
