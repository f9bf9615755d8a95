#pragma once
// Minimal JSON object writer for metrics files (flat keys; numbers, strings, number arrays).
#include <fstream>
#include <string>
#include <vector>

namespace delta::analysis {

class MetricsWriter {
 public:
  explicit MetricsWriter(const std::string& path);
  ~MetricsWriter();
  void Number(const std::string& key, double v);
  void Text(const std::string& key, const std::string& v);
  void Numbers(const std::string& key, const std::vector<double>& v);
  void Raw(const std::string& key, const std::string& json);

 private:
  void Key(const std::string& key);
  std::ofstream out_;
  bool first_ = true;
};

}  // namespace delta::analysis
