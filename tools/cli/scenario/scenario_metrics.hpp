#pragma once
// The metrics of one scenario run, in insertion order, written as DIR/metrics.json and read back
// by the demo report and the scenario tests.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace delta::tools {

class Metrics {
 public:
  void Set(const std::string& key, double v);
  void Set(const std::string& key, bool v);
  void Set(const std::string& key, const char* v) { Set(key, std::string(v)); }
  void Set(const std::string& key, const std::string& v);
  void Set(const std::string& key, const Eigen::Vector3d& v);
  void Set(const std::string& key, const std::vector<std::string>& v);
  void Set(const std::string& key, const std::vector<double>& v);
  // The JSON text of the value stored under `key`; empty when absent.
  std::string Raw(const std::string& key) const;
  double Number(const std::string& key) const;   // NaN when absent or not a number
  Eigen::Vector3d Vector(const std::string& key) const;
  bool Flag(const std::string& key) const { return Raw(key) == "true"; }
  std::string Json() const;
  void WriteJson(const std::string& path) const;

 private:
  void Put(const std::string& key, std::string json);
  std::vector<std::pair<std::string, std::string>> items_;
};

}  // namespace delta::tools
