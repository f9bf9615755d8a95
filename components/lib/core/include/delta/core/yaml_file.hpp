#pragma once
// Loads a YAML file; a missing file or malformed YAML becomes a ConfigError naming the file (and
// the line), with `what` saying which kind of file it was ("parameter file", ...).
#include <string>

#include <yaml-cpp/yaml.h>

#include "delta/core/error.hpp"

namespace delta::core {

inline YAML::Node LoadYamlFile(const std::string& path, const std::string& what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot read " + what);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
}

}  // namespace delta::core
