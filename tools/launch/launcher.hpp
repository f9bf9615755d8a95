#pragma once
// `delta launch`: starts the processes of one host from a bringup file (or all of them with
// --all-local), in dependency order with readiness taken from component heartbeats, echoes
// their logs with a prefix, restarts them per policy (delay, rate limit), and shuts down in
// reverse order (SIGTERM, then SIGKILL after the process's timeout).
//
// Exit codes: 0 stopped by signal/duration or all processes ended cleanly; 1 a required
// process failed (or gave up restarting); 2 configuration error; 3 a dependency never became
// ready.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "delta/runtime/bringup.hpp"
#include "delta/runtime/dds_config.hpp"

namespace delta::tools {

struct LaunchOptions {
  std::string host;  // run the processes of this host ("" = all with all_local)
  bool all_local = false;
  std::optional<double> duration_s;
  std::string bin_dir;                  // where delta_host lives; substituted for ${bin} in commands
  std::vector<std::string> pass_flags;  // forwarded to delta_host (--domain, --log-level, ...)
  runtime::DdsConfig dds;               // for the launcher's own participant (readiness)
  // A Cyclone configuration file for every child (DELTA_DDS_CONFIG, so that command processes
  // such as the simulator use it too); "": the children resolve their own (the loopback default).
  std::string dds_config_file;
  // ${name} in the bringup's commands (beside ${bin} and ${bringup}): lockstep_parties.
  std::map<std::string, std::string> variables;
};

int Launch(const runtime::Bringup& bringup, const LaunchOptions& options);

}  // namespace delta::tools
