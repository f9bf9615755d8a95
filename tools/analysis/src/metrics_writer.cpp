#include "delta/analysis/metrics_writer.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace delta::analysis {

namespace {

nlohmann::ordered_json Num(double v) {
  if (!std::isfinite(v)) return nullptr;
  return Rounded(v, 10);
}

}  // namespace

double Rounded(double v, int digits) {
  if (!std::isfinite(v)) return v;
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return std::strtod(text, nullptr);
}

// Opened here, so that an unwritable path is an error before the analysis runs.
MetricsWriter::MetricsWriter(const std::string& path) : path_(path) {
  if (!std::ofstream(path)) throw std::runtime_error("cannot write " + path);
}

MetricsWriter::~MetricsWriter() { std::ofstream(path_) << json_.dump(2) << "\n"; }

void MetricsWriter::Number(const std::string& key, double v) { json_[key] = Num(v); }

void MetricsWriter::Text(const std::string& key, const std::string& v) { json_[key] = v; }

void MetricsWriter::Numbers(const std::string& key, const std::vector<double>& v) {
  auto a = nlohmann::ordered_json::array();
  for (double x : v) a.push_back(Num(x));
  json_[key] = std::move(a);
}

void MetricsWriter::Value(const std::string& key, nlohmann::ordered_json v) { json_[key] = std::move(v); }

}  // namespace delta::analysis
