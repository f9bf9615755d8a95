#include "private_bringup.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace delta::tools {

namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("bringup '" + path + "': cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The file's `include:` value ("" if none).
std::string IncludeOf(const std::string& text) {
  const YAML::Node root = YAML::Load(text);
  return root.IsMap() && root["include"] ? root["include"].as<std::string>() : std::string();
}

}  // namespace

PrivateBringup::PrivateBringup(const std::string& original,
                               const std::vector<std::pair<std::string, std::string>>& replacements,
                               const std::string& tag) {
  // The file and the files it includes, each copied beside its original with the edits applied
  // where they match (the strings to replace are often in an included file), and each copy
  // including the next copy.
  const std::filesystem::path dir = std::filesystem::path(original).parent_path();
  std::vector<std::string> names = {std::filesystem::path(original).filename().string()};
  std::vector<std::string> texts = {ReadText(original)};
  for (std::string inc; !(inc = IncludeOf(texts.back())).empty() && names.size() < 8;) {
    names.push_back(inc);
    texts.push_back(ReadText((dir / inc).string()));
  }
  for (const auto& [replace, with] : replacements) {
    // An edit that finds nothing would run the original (a shared pty link, a restart policy
    // left in): say which, instead of running something else than was asked.
    bool found = false;
    for (auto& text : texts) {
      if (replace.empty() || text.find(replace) == std::string::npos) continue;
      found = true;
      for (auto at = text.find(replace); at != std::string::npos; at = text.find(replace, at + with.size()))
        text.replace(at, replace.size(), with);
    }
    if (!found)
      throw std::runtime_error("bringup '" + original + "': the private copy's edit found no '" + replace + "'");
  }
  for (size_t i = 0; i < texts.size(); ++i) {
    if (i + 1 < texts.size()) {
      const std::regex include_line("(^|\\n)include:[^\\n]*");
      texts[i] = std::regex_replace(texts[i], include_line, "$1include: ." + tag + "_" + names[i + 1],
                                    std::regex_constants::format_first_only);
    }
    const std::string path = (dir / ("." + tag + "_" + names[i])).string();
    std::ofstream out(path);
    if (!(out << texts[i])) throw std::runtime_error("bringup copy '" + path + "': cannot be written");
    paths_.push_back(path);
  }
}

PrivateBringup::~PrivateBringup() {
  for (const auto& p : paths_) std::remove(p.c_str());
}

}  // namespace delta::tools
