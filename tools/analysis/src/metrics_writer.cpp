#include "delta/analysis/metrics_writer.hpp"

#include <cmath>
#include <iomanip>
#include <stdexcept>

namespace delta::analysis {

MetricsWriter::MetricsWriter(const std::string& path) : out_(path) {
  if (!out_) throw std::runtime_error("cannot write " + path);
  out_ << "{";
  out_ << std::setprecision(10);
}

MetricsWriter::~MetricsWriter() { out_ << "\n}\n"; }

void MetricsWriter::Key(const std::string& key) {
  out_ << (first_ ? "\n  " : ",\n  ") << '"' << key << "\": ";
  first_ = false;
}

void MetricsWriter::Number(const std::string& key, double v) {
  Key(key);
  if (std::isfinite(v)) out_ << v;
  else out_ << "null";
}

void MetricsWriter::Text(const std::string& key, const std::string& v) {
  Key(key);
  out_ << '"' << v << '"';
}

void MetricsWriter::Numbers(const std::string& key, const std::vector<double>& v) {
  Key(key);
  out_ << "[";
  for (size_t i = 0; i < v.size(); ++i) out_ << (i ? ", " : "") << v[i];
  out_ << "]";
}

void MetricsWriter::Raw(const std::string& key, const std::string& json) {
  Key(key);
  out_ << json;
}

}  // namespace delta::analysis
