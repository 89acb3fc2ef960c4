#include "common/log.h"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

namespace cobot::log {

void init(const std::string& process, const std::string& level,
          const std::optional<std::filesystem::path>& file) {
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

}  // namespace cobot::log
