#pragma once
// The fault-drill matrix as one command (`delta scenario drills`): see drill_matrix.cpp.
#include <string>

namespace delta::tools {

struct DrillMatrixOptions {
  std::string out = "results/drills";
  unsigned first_seed = 4000;  // cell k runs on first_seed + k (as the drill tests do)
  int domain = 0;              // the one domain rule: --domain, then DELTA_DOMAIN_ID, then 0
  std::string partition;
};

// Runs every cell; returns the number that did not end as the table says.
int RunDrillMatrix(const DrillMatrixOptions& o);

}  // namespace delta::tools
