#include "dds_flags.hpp"

#include <CLI/CLI.hpp>

namespace delta::tools {

void AddDdsFlags(CLI::App& app, DdsFlags& flags) {
  app.add_option("--domain", flags.domain, "DDS domain id (default: DELTA_DOMAIN_ID, then 0)");
  app.add_option("--dds-config", flags.config, "Cyclone DDS configuration file (default: the loopback-only one)");
  app.add_option("--partition", flags.partition, "DDS partition of every topic");
  app.add_option("--log-level", flags.log_level, "trace|debug|info|warn|error|critical|off");
}

runtime::DdsConfig ResolveDds(const DdsFlags& flags, int fallback_domain, const std::string& fallback_config,
                              const std::string& fallback_partition) {
  return runtime::ResolveDdsConfig(flags.domain.value_or(fallback_domain),
                                   flags.config.empty() ? fallback_config : flags.config,
                                   flags.partition.empty() ? fallback_partition : flags.partition);
}

}  // namespace delta::tools
