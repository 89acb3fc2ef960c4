#include "common/log.h"
#include "common/throttle.h"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

namespace cobot::log {

void init(const std::string& process, const std::string& level, const std::optional<std::filesystem::path>& file) {
  std::vector<spdlog::sink_ptr> sinks{std::make_shared<spdlog::sinks::stderr_color_sink_mt>()};
  if (file) {
    std::filesystem::create_directories(file->parent_path());
    sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(file->string()));
  }
  auto logger = std::make_shared<spdlog::logger>(process, sinks.begin(), sinks.end());
  logger->set_pattern("%H:%M:%S.%e [%n] %^%l%$ %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

Throttle::Throttle(std::chrono::steady_clock::duration period, int burst) : period_(period), burst_(burst) {}

bool Throttle::admit(std::string_view key, std::uint64_t& held_back) {
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard lock(mutex_);
  auto it = windows_.find(key);
  if (it == windows_.end()) {
    if (windows_.size() >= 256) windows_.clear();  // keys are a small fixed set; this is a backstop
    it = windows_.emplace(std::string(key), Window{now, 0, 0}).first;
  }
  Window& w = it->second;
  if (now - w.start >= period_) {
    w.start = now;
    w.written = 0;
  }
  if (w.written >= burst_) {
    ++w.held_back;
    return false;
  }
  ++w.written;
  held_back = w.held_back;
  w.held_back = 0;
  return true;
}

std::string heldBack(std::uint64_t count) {
  return count == 0 ? std::string() : " (" + std::to_string(count) + " more like it not logged)";
}

}  // namespace cobot::log
