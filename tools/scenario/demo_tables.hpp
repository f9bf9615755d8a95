#pragma once
// Formatting shared by the demo report's sections: metric tables (SIL twin next to the paper)
// and the timing line every scenario gets.
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenario/scenario_metrics.hpp"

namespace delta::tools::report {

inline std::string V(const Eigen::Vector3d& v) {
  char b[96];
  std::snprintf(b, sizeof b, "%.4f, %.4f, %.4f", v.x(), v.y(), v.z());
  return b;
}

inline std::string N(double v, const char* fmt = "%.4g") {
  char b[48];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

struct Row {
  const char* metric;
  std::string ours, paper;
};

inline void Table(std::ostream& r, const std::vector<Row>& rows) {
  r << "| metric | SIL twin | paper |\n|---|---|---|\n";
  for (const auto& row : rows) r << "| " << row.metric << " | " << row.ours << " | " << row.paper << " |\n";
  r << "\n";
}

inline void Timing(std::ostream& r, const Metrics& m) {
  r << "Timing: " << N(m.Number("wall_seconds"), "%.1f") << " s wall, real-time factor "
    << N(m.Number("real_time_factor")) << "; allocation p99 " << N(m.Number("allocation_p99_us"), "%.0f")
    << " us (mean " << N(m.Number("allocation_mean_us"), "%.0f") << " us, "
    << N(m.Number("allocation_fallbacks"), "%.0f") << " fallbacks";
  // Where the mission flew: the ground allocator idles in the air (README, Ground stack).
  if (m.Number("takeoffs") > 0)
    r << "; ground allocator solves in flight " << N(m.Number("ground_solves_in_flight"), "%.0f");
  r << "); IMU-to-board-command chain latency p50 " << N(m.Number("chain_latency_p50_us"), "%.0f") << " us, p99 "
    << N(m.Number("chain_latency_p99_us"), "%.0f") << " us.\n\n";
}

}  // namespace delta::tools::report
