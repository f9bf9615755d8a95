#pragma once
// A private copy of a bringup file (and of the files it includes) with strings (typically the
// twin's pty link path) replaced, so that several copies of the same stack can run side by side
// (tests, scenarios). The copy sits
// beside the original, because relative params/config paths resolve against the file's folder,
// and is removed on destruction. Names starting with "." in bringup/ are git-ignored.
#include <string>
#include <utility>
#include <vector>

namespace delta::tools {

class PrivateBringup {
 public:
  // Throws std::runtime_error naming the file when `original` cannot be read, an edit finds
  // nothing to replace, or the copy cannot be written.
  PrivateBringup(const std::string& original, const std::string& replace, const std::string& with,
                 const std::string& tag)
      : PrivateBringup(original, {{replace, with}}, tag) {}
  // Every (replace, with) pair applied in order.
  PrivateBringup(const std::string& original, const std::vector<std::pair<std::string, std::string>>& replacements,
                 const std::string& tag);
  ~PrivateBringup();
  PrivateBringup(const PrivateBringup&) = delete;
  PrivateBringup& operator=(const PrivateBringup&) = delete;
  const std::string& path() const { return paths_.front(); }

 private:
  std::vector<std::string> paths_;  // the copy, then the copies of the files it includes
};

}  // namespace delta::tools
