#pragma once
// A prop of a scene file (config/scenes/*.yaml, delta_sim --objects), as the scenarios that need
// one read it: the grasp's box, the transport's tool.
#include <string>

#include <yaml-cpp/yaml.h>

namespace delta::tools {

// The first prop of `kind` in `scene` (a reference into it: edits go to the scene); a ConfigError
// naming `scene_path` and `needed_by` when the scene has none.
YAML::Node ScenePropOfKind(const YAML::Node& scene, const std::string& kind, const std::string& scene_path,
                           const std::string& needed_by);

}  // namespace delta::tools
