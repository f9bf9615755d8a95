#include "private_bringup.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "delta/runtime/bringup.hpp"

namespace delta::tools {

PrivateBringup::PrivateBringup(const std::string& original,
                               const std::vector<std::pair<std::string, std::string>>& replacements,
                               const std::string& tag) {
  std::ifstream in(original);
  if (!in) throw std::runtime_error("bringup '" + original + "': cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::filesystem::path src(original);
  path_ = (src.parent_path() / ("." + tag + "_" + src.filename().string())).string();
  std::string text = ss.str();
  // A file that includes another is edited as the whole it stands for: the strings to replace
  // (the twin's link) are usually in the included file.
  if (const YAML::Node raw = YAML::Load(text); raw.IsMap() && raw["include"]) {
    YAML::Emitter e;
    e << runtime::LoadBringupYaml(original);
    text = "# " + original + " with its includes merged\n" + std::string(e.c_str()) + "\n";
  }
  for (const auto& [replace, with] : replacements) {
    // An edit that finds nothing would run the original (a shared pty link, a restart policy
    // left in): say which, instead of running something else than was asked.
    if (replace.empty() || text.find(replace) == std::string::npos) {
      throw std::runtime_error("bringup '" + original + "': the private copy's edit found no '" + replace + "'");
    }
    for (auto at = text.find(replace); !replace.empty() && at != std::string::npos;
         at = text.find(replace, at + with.size()))
      text.replace(at, replace.size(), with);
  }
  std::ofstream out(path_);
  if (!(out << text)) throw std::runtime_error("bringup copy '" + path_ + "': cannot be written");
}

PrivateBringup::~PrivateBringup() { std::remove(path_.c_str()); }

}  // namespace delta::tools
