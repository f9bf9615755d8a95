#pragma once
// Which DDS domain and Cyclone configuration a process uses. The project's default
// configuration (config/cyclonedds.xml, embedded at build time) is loopback-only; a user
// config replaces it only when passed explicitly (--dds-config FILE or DELTA_DDS_CONFIG).
#include <string>

namespace delta::runtime {

struct DdsConfig {
  int domain_id = 0;
  std::string xml;        // Cyclone configuration XML given to dds_create_domain
  std::string source;     // where xml came from (file path or "built-in loopback default")
  std::string partition;  // DDS partition on every publisher/subscriber ("" = default)
};

// The embedded copy of config/cyclonedds.xml.
const std::string& DefaultCycloneXml();

// Resolves the configuration from explicit values, then the environment
// (DELTA_DOMAIN_ID, DELTA_DDS_CONFIG, DELTA_PARTITION), then the defaults.
// domain_id < 0 and empty strings mean "not given". Throws ConfigError on an unreadable file
// or an out-of-range domain id.
DdsConfig ResolveDdsConfig(int domain_id = -1, const std::string& config_file = "", const std::string& partition = "");

}  // namespace delta::runtime
