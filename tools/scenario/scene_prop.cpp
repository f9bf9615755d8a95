#include "scenario/scene_prop.hpp"

#include "delta/runtime/error.hpp"

namespace delta::tools {

YAML::Node ScenePropOfKind(const YAML::Node& scene, const std::string& kind, const std::string& scene_path,
                           const std::string& needed_by) {
  const YAML::Node props = scene["props"];
  for (size_t i = 0; props && i < props.size(); ++i) {
    if (props[i]["kind"] && props[i]["kind"].as<std::string>() == kind) return props[i];
  }
  throw runtime::ConfigError(scene_path + ": " + needed_by + " needs a prop of kind " + kind);
}

}  // namespace delta::tools
