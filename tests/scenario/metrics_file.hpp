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

// Two runs of one lockstep scenario with the same seed: the metrics without the wall-clock figures
// (which differ by nature) and the CSV, text for text.
struct SeededRun {
  std::string simulated_metrics, csv;
};

inline SeededRun ReadSeededRun(const std::string& out, const std::string& csv_name) {
  std::ifstream m(out + "/metrics.json"), c(out + "/" + csv_name);
  std::stringstream ms, cs;
  for (std::string line; std::getline(m, line);) {
    if (line.find("wall") == std::string::npos && line.find("real_time") == std::string::npos && line.find("allocation_") == std::string::npos)
      ms << line << "\n";
  }
  cs << c.rdbuf();
  return {ms.str(), cs.str()};
}

}  // namespace delta::testing
