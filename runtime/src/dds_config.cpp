#include "delta/runtime/dds_config.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "delta/runtime/error.hpp"

namespace delta::runtime {

extern const char* const kEmbeddedCycloneXml;  // generated from config/cyclonedds.xml

const std::string& DefaultCycloneXml() {
  static const std::string kXml = kEmbeddedCycloneXml;
  return kXml;
}

namespace {

std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : std::string();
}

std::string ReadFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw ConfigError(what + ": cannot read DDS configuration file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int ParseDomain(const std::string& text, const std::string& what) {
  char* end = nullptr;
  long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0') {
    throw ConfigError(what + ": domain id '" + text + "' is not an integer");
  }
  if (v < 0 || v > 230) {
    throw ConfigError(what + ": domain id " + text + " out of range [0, 230]");
  }
  return static_cast<int>(v);
}

}  // namespace

DdsConfig ResolveDdsConfig(int domain_id, const std::string& config_file, const std::string& partition) {
  DdsConfig c;
  if (domain_id >= 0) {
    c.domain_id = ParseDomain(std::to_string(domain_id), "--domain");
  } else if (auto env = Env("DELTA_DOMAIN_ID"); !env.empty()) {
    c.domain_id = ParseDomain(env, "DELTA_DOMAIN_ID");
  }
  if (!config_file.empty()) {
    c.xml = ReadFile(config_file, "--dds-config");
    c.source = config_file;
  } else if (auto env = Env("DELTA_DDS_CONFIG"); !env.empty()) {
    c.xml = ReadFile(env, "DELTA_DDS_CONFIG");
    c.source = env;
  } else {
    c.xml = DefaultCycloneXml();
    c.source = "built-in loopback default (config/cyclonedds.xml)";
  }
  c.partition = !partition.empty() ? partition : Env("DELTA_PARTITION");
  return c;
}

}  // namespace delta::runtime
