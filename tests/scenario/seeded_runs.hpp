#pragma once
// Lockstep determinism checks shared by the scenario tests: two runs of one seed must agree in
// every simulated figure and in their logs, whichever deployment ran them.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "metrics_file.hpp"

namespace delta::testing {

// The runs were asked for `seed`, their simulated metrics are equal (numbers exactly), and their
// logs match text for text; a log shorter than a few hundred samples would prove nothing.
inline void ExpectIdenticalRuns(const SeededRun& a, const SeededRun& b, int seed, const std::string& what) {
  EXPECT_EQ(a.simulated_metrics.value("seed", -1), seed) << a.simulated_metrics.dump(2);
  EXPECT_EQ(a.simulated_metrics, b.simulated_metrics)
      << nlohmann::json::diff(a.simulated_metrics, b.simulated_metrics).dump(2);
  EXPECT_GT(a.csv.size(), 10000u) << what;
  EXPECT_TRUE(a.csv == b.csv) << what << " differ";
}

}  // namespace delta::testing
