#include "scenario/scenario_metrics.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "delta/runtime/error.hpp"

namespace delta::tools {

namespace {

// Six significant digits, as the metrics have always been written: more would be noise, and the
// same value reads back as the same number. JSON has no NaN: a metric that could not be measured
// is null.
nlohmann::ordered_json Num(double v) {
  if (!std::isfinite(v)) return nullptr;
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return std::strtod(text, nullptr);
}

}  // namespace

void Metrics::Set(const std::string& key, double v) { json_[key] = Num(v); }
void Metrics::Set(const std::string& key, bool v) { json_[key] = v; }
void Metrics::Set(const std::string& key, const std::string& v) { json_[key] = v; }
void Metrics::Set(const std::string& key, const Eigen::Vector3d& v) {
  json_[key] = {Num(v.x()), Num(v.y()), Num(v.z())};
}
void Metrics::Set(const std::string& key, const std::vector<double>& v) {
  auto a = nlohmann::ordered_json::array();
  for (double x : v) a.push_back(Num(x));
  json_[key] = std::move(a);
}
void Metrics::Set(const std::string& key, const std::vector<std::string>& v) { json_[key] = v; }

std::string Metrics::Raw(const std::string& key) const {
  const auto it = json_.find(key);
  return it == json_.end() ? "" : it->dump();
}

std::string Metrics::Text(const std::string& key) const {
  const auto it = json_.find(key);
  return it == json_.end() || !it->is_string() ? "" : it->get<std::string>();
}

std::vector<std::string> Metrics::Strings(const std::string& key) const {
  std::vector<std::string> out;
  const auto it = json_.find(key);
  if (it == json_.end() || !it->is_array()) return out;
  for (const auto& v : *it)
    if (v.is_string()) out.push_back(v.get<std::string>());
  return out;
}

double Metrics::Number(const std::string& key) const {
  const auto it = json_.find(key);
  return it == json_.end() || !it->is_number() ? NAN : it->get<double>();
}

Eigen::Vector3d Metrics::Vector(const std::string& key) const {
  Eigen::Vector3d v = Eigen::Vector3d::Constant(NAN);
  const auto it = json_.find(key);
  if (it == json_.end() || !it->is_array()) return v;
  for (size_t k = 0; k < 3 && k < it->size(); ++k) v[k] = (*it)[k].is_number() ? (*it)[k].get<double>() : NAN;
  return v;
}

bool Metrics::Flag(const std::string& key) const {
  const auto it = json_.find(key);
  return it != json_.end() && it->is_boolean() && it->get<bool>();
}

std::string Metrics::Json() const { return json_.dump(2) + "\n"; }

void Metrics::WriteJson(const std::string& path) const {
  std::ofstream f(path);
  if (!f) throw runtime::ConfigError("cannot write metrics to '" + path + "'");
  f << Json();
}

}  // namespace delta::tools
