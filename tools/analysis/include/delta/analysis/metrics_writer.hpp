#pragma once
// The metrics file of an analysis (DIR/metrics.json): a JSON object in insertion order, written
// by nlohmann-json when the writer goes out of scope. Numbers keep 10 significant digits (as the
// files always had); a number that is not finite is null.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace delta::analysis {

// v to `digits` significant digits (what a text file of that precision would read back as).
double Rounded(double v, int digits);

class MetricsWriter {
 public:
  explicit MetricsWriter(const std::string& path);
  ~MetricsWriter();
  void Number(const std::string& key, double v);
  void Text(const std::string& key, const std::string& v);
  void Numbers(const std::string& key, const std::vector<double>& v);
  // Any JSON value (arrays of records, nested objects).
  void Value(const std::string& key, nlohmann::ordered_json v);

 private:
  std::string path_;
  nlohmann::ordered_json json_ = nlohmann::ordered_json::object();
};

}  // namespace delta::analysis
