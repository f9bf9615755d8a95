#include "delta/runtime/logging.hpp"

#include <cstdlib>
#include <mutex>

#include <spdlog/sinks/stdout_sinks.h>

#include "delta/runtime/error.hpp"

namespace delta::runtime {

namespace {
std::mutex g_mu;
spdlog::level::level_enum g_level = spdlog::level::info;
}  // namespace

void ConfigureLogging(const std::string& level) {
  std::string l = level;
  if (l.empty()) {
    const char* env = std::getenv("DELTA_LOG_LEVEL");
    l = env ? env : "info";
  }
  auto parsed = spdlog::level::from_str(l);
  if (parsed == spdlog::level::off && l != "off") {
    throw ConfigError("log level '" + l + "' unknown (trace, debug, info, warn, error, critical, off)");
  }
  std::lock_guard lock(g_mu);
  g_level = parsed;
  spdlog::set_level(parsed);
}

std::shared_ptr<spdlog::logger> MakeLogger(const std::string& name) {
  std::lock_guard lock(g_mu);
  if (auto existing = spdlog::get(name)) return existing;
  auto logger = std::make_shared<spdlog::logger>(name, std::make_shared<spdlog::sinks::stdout_sink_mt>());
  logger->set_pattern("%H:%M:%S.%e [%n] %l: %v");
  logger->set_level(g_level);
  logger->flush_on(spdlog::level::info);
  spdlog::register_logger(logger);
  return logger;
}

}  // namespace delta::runtime
