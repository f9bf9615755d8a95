#include "tool_paths.hpp"

#include <climits>
#include <cstdlib>
#include <filesystem>

#include <unistd.h>

namespace delta::tools {

std::string BinDir() {
  char buf[PATH_MAX] = {0};
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  return std::filesystem::path(std::string(buf, static_cast<size_t>(n))).parent_path().string();
}

std::string SourceDir() {
  const char* env = std::getenv("DELTA_SOURCE_DIR");
  return env ? env : DELTA_SOURCE_DIR_DEFAULT;
}

}  // namespace delta::tools
