#pragma once
// Scene files for the twin's tests: written to the test's temporary folder, loaded back.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "delta/core/error.hpp"
#include "twin/scene.hpp"

namespace delta::sim::testing {

// `text` as TempDir()/scene_<name>.yaml; its path.
inline std::string WriteScene(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/scene_" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

// The error of loading `text`, or "" when it loads.
inline std::string SceneLoadError(const std::string& name, const std::string& text) {
  try {
    LoadScene(WriteScene(name, text));
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace delta::sim::testing
