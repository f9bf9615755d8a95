#pragma once
// The flags every DDS-using command accepts, and the one rule that turns them into a DDS
// configuration: --domain, then the fallback (a bringup file's domain_id; no verb has a default of
// its own), then DELTA_DOMAIN_ID, then 0; the same order for the configuration file and the
// partition. A scenario and `delta topic echo` with the same (or no) flags and environment meet on
// one domain. Verbs parsed with CLI11 add the flags with AddDdsFlags; the others go through Args
// (cli_args.hpp), which fills the same struct.
#include <optional>
#include <string>

#include "delta/runtime/dds_config.hpp"

namespace CLI {
class App;
}

namespace delta::tools {

struct DdsFlags {
  std::optional<int> domain;
  std::string config, partition;
  std::string log_level;  // empty: DELTA_LOG_LEVEL, then info (runtime::ConfigureLogging)
};

// --domain N, --dds-config FILE, --partition P, --log-level L on `app`, written to `flags`.
void AddDdsFlags(CLI::App& app, DdsFlags& flags);

runtime::DdsConfig ResolveDds(const DdsFlags& flags, int fallback_domain = -1, const std::string& fallback_config = "",
                              const std::string& fallback_partition = "");

}  // namespace delta::tools
