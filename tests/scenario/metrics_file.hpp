#pragma once
// Reads a scenario's metrics.json (nlohmann-json) for assertions; a missing file or key, or a
// null, reads as NaN (false for a flag), so that the assertion fails visibly and text() shows why.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace delta::testing {

class MetricsFile {
 public:
  explicit MetricsFile(const std::string& path) {
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    text_ = ss.str();
    json_ = nlohmann::json::parse(text_, nullptr, /*allow_exceptions=*/false);
    if (json_.is_discarded()) text_ = path + ": not a JSON file:\n" + text_;
  }
  const std::string& text() const { return text_; }
  const nlohmann::json& json() const { return json_; }
  double Number(const std::string& key) const {
    const auto* v = Find(key);
    return v && v->is_number() ? v->get<double>() : NAN;
  }
  std::string Text(const std::string& key) const {
    const auto* v = Find(key);
    return v && v->is_string() ? v->get<std::string>() : "";
  }
  Eigen::Vector3d Vector(const std::string& key) const {
    Eigen::Vector3d out = Eigen::Vector3d::Constant(NAN);
    const auto* v = Find(key);
    if (!v || !v->is_array() || v->size() != 3) return out;
    for (size_t k = 0; k < 3; ++k) out[static_cast<int>(k)] = (*v)[k].is_number() ? (*v)[k].get<double>() : NAN;
    return out;
  }
  bool Flag(const std::string& key) const {
    const auto* v = Find(key);
    return v && v->is_boolean() && v->get<bool>();
  }

 private:
  const nlohmann::json* Find(const std::string& key) const {
    if (!json_.is_object()) return nullptr;
    const auto it = json_.find(key);
    return it == json_.end() ? nullptr : &*it;
  }
  std::string text_;
  nlohmann::json json_;
};

// The figures of a run that do not depend on the machine: everything but wall-clock time, the
// real-time factor, the allocation's solve times, start-up and the control chain's latencies
// (which differ by nature). The same rule as tools/analysis/compare_runs.py's MACHINE.
inline nlohmann::json SimulatedMetrics(const nlohmann::json& metrics) {
  static const char* const kMachine[] = {"wall", "real_time", "allocation_", "startup", "chain_latency", "chain_hops"};
  nlohmann::json out = nlohmann::json::object();
  if (!metrics.is_object()) return out;
  for (const auto& [k, v] : metrics.items()) {
    if (std::none_of(std::begin(kMachine), std::end(kMachine),
                     [&](const char* s) { return k.find(s) != std::string::npos; })) {
      out[k] = v;
    }
  }
  return out;
}

// Two runs of one lockstep scenario with the same seed: the simulated metrics (parsed, numbers
// exactly equal) and the CSV, text for text.
struct SeededRun {
  nlohmann::json simulated_metrics;
  std::string csv;
};

inline SeededRun ReadSeededRun(const std::string& out, const std::string& csv_name) {
  std::ifstream c(out + "/" + csv_name);
  std::stringstream cs;
  cs << c.rdbuf();
  return {SimulatedMetrics(MetricsFile(out + "/metrics.json").json()), cs.str()};
}

}  // namespace delta::testing
