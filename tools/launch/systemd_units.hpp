#pragma once
#include <string>

#include "delta/runtime/bringup.hpp"

namespace delta::tools {

// Writes one systemd service per process of `host` (Restart/RestartSec/StartLimit* mapped from
// the bringup's restart policy, After/Requires from depends_on) and a delta.target grouping
// them. Returns the number of units written; throws ConfigError when DIR cannot be written.
int EmitSystemdUnits(const runtime::Bringup& bringup, const std::string& host, const std::string& dir,
                     const std::string& bin_dir);

}  // namespace delta::tools
