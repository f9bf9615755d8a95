#pragma once
// spdlog loggers named after the component; level from --log-level or DELTA_LOG_LEVEL.
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

namespace delta::runtime {

// Sets the default level for loggers created afterwards ("" = DELTA_LOG_LEVEL or info).
// Throws ConfigError for an unknown level name.
void ConfigureLogging(const std::string& level = "");
std::shared_ptr<spdlog::logger> MakeLogger(const std::string& name);

}  // namespace delta::runtime
