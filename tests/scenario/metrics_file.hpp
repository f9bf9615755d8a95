#pragma once
// Reads a scenario's metrics.json (flat object of numbers, booleans, strings and 3-vectors) for
// assertions; a missing key or a null value reads as NaN, so that the assertion fails visibly.
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <Eigen/Core>

namespace delta::testing {

class MetricsFile {
 public:
  explicit MetricsFile(const std::string& path) {
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    text_ = ss.str();
  }
  const std::string& text() const { return text_; }
  double Number(const std::string& key) const {
    std::smatch m;
    if (!std::regex_search(text_, m, std::regex("\"" + key + "\": (-?[0-9.eE+-]+)"))) return NAN;
    return std::stod(m[1]);
  }
  Eigen::Vector3d Vector(const std::string& key) const {
    std::smatch m;
    const std::string num = "(-?[0-9.eE+-]+|null)";
    if (!std::regex_search(text_, m, std::regex("\"" + key + "\": \\[" + num + ", " + num + ", " + num + "\\]"))) return Eigen::Vector3d::Constant(NAN);
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = m[k + 1] == "null" ? NAN : std::stod(m[k + 1]);
    return v;
  }
  bool Flag(const std::string& key) const { return text_.find("\"" + key + "\": true") != std::string::npos; }

 private:
  std::string text_;
};

}  // namespace delta::testing
