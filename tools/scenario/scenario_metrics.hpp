#pragma once
// The metrics of one scenario run, in insertion order, written as DIR/metrics.json and read back
// by the demo report and the scenario tests. nlohmann-json writes it (strings escaped as JSON
// says: a failure reason may quote a log line).
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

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
  double Number(const std::string& key) const;  // NaN when absent or not a number
  Eigen::Vector3d Vector(const std::string& key) const;
  bool Flag(const std::string& key) const;                         // false when absent or not a boolean
  std::string Text(const std::string& key) const;                  // empty when absent or not a string
  std::vector<std::string> Strings(const std::string& key) const;  // empty when absent; non-strings skipped
  std::string Json() const;
  void WriteJson(const std::string& path) const;

 private:
  nlohmann::ordered_json json_ = nlohmann::ordered_json::object();
};

}  // namespace delta::tools
