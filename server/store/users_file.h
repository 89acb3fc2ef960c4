// The users file: the people the server knows at start (name, email, role), read from YAML
//
//   users:
//     - name: Alice Smith
//       email: alice@example.org
//       role: administrator      # or "user" (the default)
//
// and written into the task database, where users booked later by name are remembered too.
#pragma once

#include "server/store/task_store.h"

#include <filesystem>
#include <vector>

namespace cobot {

// Throws ConfigError naming the file and entry on a missing name, an implausible email, an
// unknown role or key, or a name given twice (ignoring case).
std::vector<User> loadUsers(const std::filesystem::path& path);

// loadUsers() then upserts every user in one transaction; returns how many.
std::size_t seedUsers(TaskStore& store, const std::filesystem::path& path);

}  // namespace cobot
