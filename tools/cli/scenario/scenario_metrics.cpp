#include "scenario/scenario_metrics.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "delta/runtime/error.hpp"

namespace delta::tools {

namespace {

// JSON has no NaN: a metric that could not be measured is null.
std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

std::string Quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

}  // namespace

void Metrics::Put(const std::string& key, std::string json) {
  for (auto& [k, v] : items_) {
    if (k == key) {
      v = std::move(json);
      return;
    }
  }
  items_.emplace_back(key, std::move(json));
}

void Metrics::Set(const std::string& key, double v) { Put(key, Num(v)); }
void Metrics::Set(const std::string& key, bool v) { Put(key, v ? "true" : "false"); }
void Metrics::Set(const std::string& key, const std::string& v) { Put(key, Quote(v)); }
void Metrics::Set(const std::string& key, const Eigen::Vector3d& v) {
  std::string s = "[";
  s += Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + "]";
  Put(key, s);
}
void Metrics::Set(const std::string& key, const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Num(v[i]);
  Put(key, s + "]");
}

void Metrics::Set(const std::string& key, const std::vector<std::string>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Quote(v[i]);
  Put(key, s + "]");
}

std::string Metrics::Raw(const std::string& key) const {
  for (const auto& [k, v] : items_) {
    if (k == key) return v;
  }
  return "";
}

double Metrics::Number(const std::string& key) const {
  const std::string r = Raw(key);
  char* end = nullptr;
  const double d = std::strtod(r.c_str(), &end);
  return r.empty() || *end != '\0' ? NAN : d;
}

Eigen::Vector3d Metrics::Vector(const std::string& key) const {
  std::string r = Raw(key);
  Eigen::Vector3d v = Eigen::Vector3d::Constant(NAN);
  if (r.size() < 2 || r.front() != '[') return v;
  std::stringstream ss(r.substr(1, r.size() - 2));
  std::string item;
  for (int k = 0; k < 3 && std::getline(ss, item, ','); ++k) v[k] = item.find("null") != std::string::npos ? NAN : std::stod(item);
  return v;
}

std::string Metrics::Json() const {
  std::string s = "{\n";
  for (size_t i = 0; i < items_.size(); ++i) s += "  " + Quote(items_[i].first) + ": " + items_[i].second + (i + 1 < items_.size() ? ",\n" : "\n");
  return s + "}\n";
}

void Metrics::WriteJson(const std::string& path) const {
  std::ofstream f(path);
  if (!f) throw runtime::ConfigError("cannot write metrics to '" + path + "'");
  f << Json();
}

}  // namespace delta::tools
