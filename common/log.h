// The one logging facade: every process logs through these calls (spdlog underneath),
// with the process name as prefix, to stderr and optionally to a file.
#pragma once

#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>
#include <string>

namespace cobot::log {

// Call once from main. level: "trace", "debug", "info", "warn", "error".
void init(const std::string& process, const std::string& level = "info",
          const std::optional<std::filesystem::path>& file = std::nullopt);

using spdlog::debug;
using spdlog::error;
using spdlog::info;
using spdlog::warn;

}  // namespace cobot::log
