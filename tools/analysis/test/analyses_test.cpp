// The design analyses end to end on the library entry points (the CLI adds only the plots):
// each writes a metrics.json whose figures must hold the properties below. No timing is
// asserted (the figures that are times are reported, not tested).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "delta/analysis/analyses.hpp"
#include "test_domain.hpp"

namespace delta::analysis {
namespace {

const model::RobotDescription& Delta() {
  static const auto d = model::LoadRobotDescription(testing::SourceDir() + "/config/robot_delta.yaml");
  return d;
}

// A fresh output directory per run; the metrics it wrote, parsed (JSON is YAML).
YAML::Node RunInFreshDir(int (*run)(const model::RobotDescription&, const AnalysisOptions&), const std::string& name, AnalysisOptions o = {}) {
  const auto dir = std::filesystem::temp_directory_path() / ("delta_analysis_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  o.out_dir = dir.string();
  EXPECT_EQ(run(Delta(), o), 0) << name;
  const YAML::Node metrics = YAML::LoadFile((dir / "metrics.json").string());
  std::filesystem::remove_all(dir);
  return metrics;
}

TEST(AnalysesTest, TiltDesignIsRepeatableAndAtLeastAsGoodAsThePapersTilts) {
  const YAML::Node a = RunInFreshDir(&RunTiltDesign, "tilt_a"), b = RunInFreshDir(&RunTiltDesign, "tilt_b");
  ASSERT_EQ(a["theta_opt_rad"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a["theta_opt_rad"][i].as<double>(), b["theta_opt_rad"][i].as<double>()) << "same seed, same optimum";
    EXPECT_LE(std::abs(a["theta_opt_rad"][i].as<double>()), 0.6);
  }
  // ISRES maximises the index: its optimum may not score below the paper's design on it.
  EXPECT_GE(a["objective"].as<double>(), a["objective_at_paper_theta"].as<double>());
  EXPECT_GT(a["tau_min_Nm"].as<double>(), 0.0);
}

TEST(AnalysesTest, GroundJointTorqueRequirementReproducesThePaperWithinFifteenPercent) {
  const YAML::Node m = RunInFreshDir(&RunJointTorque, "joint_torque");
  const double ground = m["ground_required_Nm"].as<double>();
  EXPECT_NEAR(ground, 7.2, 0.15 * 7.2);
  // Most configurations of the sweep are solvable, so the maximum is over a representative set.
  EXPECT_GE(m["ground_configurations_solved"].as<double>(), 0.8 * m["ground_configurations"].as<double>());
  EXPECT_GT(m["flight_required_Nm"].as<double>(), 0.0);
}

TEST(AnalysesTest, PayloadGrowsWithTheGraspFriction) {
  const YAML::Node m = RunInFreshDir(&RunPayload, "payload");
  const double mu05 = m["max_payload_kg"].as<double>(), mu1 = m["max_payload_kg_mu1"].as<double>();
  EXPECT_GT(mu05, 0.0);
  EXPECT_GE(mu1, mu05) << "a grasp with more friction holds no less";
  EXPECT_GT(m["mean_solve_ms"].as<double>(), 0.0);
}

TEST(AnalysesTest, EndEffectorForcesArePositiveAndFinite) {
  const YAML::Node m = RunInFreshDir(&RunEndEffectorForce, "ee_force");
  for (const char* key : {"max_force_x_N", "max_force_y_N"}) {
    const double f = m[key].as<double>();
    EXPECT_TRUE(std::isfinite(f)) << key;
    EXPECT_GT(f, 0.0) << key;
  }
}

TEST(AnalysesTest, AllocBenchReportsEveryCaseAndTheFastSolverSolvesTheSolvableTrials) {
  AnalysisOptions o;
  o.trials = 20;
  const YAML::Node m = RunInFreshDir(&RunAllocBench, "alloc_bench", o);
  ASSERT_EQ(m["cases"].size(), 15u);  // 3..7 links x (i), (ii), fast
  for (const auto& c : m["cases"]) {
    const double rate = c["success_rate"].as<double>();
    EXPECT_GE(rate, 0.0);
    EXPECT_LE(rate, 1.0);
  }
  ASSERT_EQ(m["feasibility"].size(), 5u);
  for (const auto& f : m["feasibility"]) EXPECT_EQ(f["fast_missed"].as<int>(), 0) << f["links"].as<int>() << " links";
  EXPECT_GT(m["ground3_p99_us"].as<double>(), 0.0);
}

}  // namespace
}  // namespace delta::analysis
