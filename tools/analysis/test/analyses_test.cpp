// The design analyses end to end on the library entry points (the CLI adds only the plots):
// each writes a metrics.json whose figures must hold the properties below. No timing is
// asserted (the figures that are times are reported, not tested).
#include "delta/analysis/analyses.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "delta/analysis/metrics_writer.hpp"
#include "robot_fixture.hpp"
#include "test_domain.hpp"

namespace delta::analysis {
namespace {

// A fresh output directory per run; the metrics it wrote, parsed (nlohmann-json).
nlohmann::json RunInFreshDir(int (*run)(const model::RobotDescription&, const AnalysisOptions&),
                             const std::string& name, AnalysisOptions o = {}) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("delta_analysis_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  o.out_dir = dir.string();
  EXPECT_EQ(run(::delta::testing::DeltaRobot(), o), 0) << name;
  std::ifstream f(dir / "metrics.json");
  const nlohmann::json metrics = nlohmann::json::parse(f);
  f.close();
  std::filesystem::remove_all(dir);
  return metrics;
}

TEST(AnalysesTest, TiltDesignIsRepeatableAndAtLeastAsGoodAsThePapersTilts) {
  const nlohmann::json a = RunInFreshDir(&RunTiltDesign, "tilt_a"), b = RunInFreshDir(&RunTiltDesign, "tilt_b");
  ASSERT_EQ(a["theta_opt_rad"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a["theta_opt_rad"][i].get<double>(), b["theta_opt_rad"][i].get<double>()) << "same seed, same optimum";
    EXPECT_LE(std::abs(a["theta_opt_rad"][i].get<double>()), 0.6);
  }
  // ISRES maximises the index: its optimum may not score below the paper's design on it.
  EXPECT_GE(a["objective"].get<double>(), a["objective_at_paper_theta"].get<double>());
  EXPECT_GT(a["tau_min_Nm"].get<double>(), 0.0);
}

TEST(AnalysesTest, GroundJointTorqueRequirementReproducesThePaperWithinFifteenPercent) {
  const nlohmann::json m = RunInFreshDir(&RunJointTorque, "joint_torque");
  const double ground = m["ground_required_Nm"].get<double>();
  EXPECT_NEAR(ground, 7.2, 0.15 * 7.2);
  // Most configurations of the sweep are solvable, so the maximum is over a representative set.
  EXPECT_GE(m["ground_configurations_solved"].get<double>(), 0.8 * m["ground_configurations"].get<double>());
  EXPECT_GT(m["flight_required_Nm"].get<double>(), 0.0);
}

TEST(AnalysesTest, PayloadGrowsWithTheGraspFriction) {
  const nlohmann::json m = RunInFreshDir(&RunPayload, "payload");
  const double mu05 = m["max_payload_kg"].get<double>(), mu1 = m["max_payload_kg_mu1"].get<double>();
  EXPECT_GT(mu05, 0.0);
  EXPECT_GE(mu1, mu05) << "a grasp with more friction holds no less";
  EXPECT_GT(m["mean_solve_ms"].get<double>(), 0.0);
}

TEST(AnalysesTest, EndEffectorForcesArePositiveAndFinite) {
  const nlohmann::json m = RunInFreshDir(&RunEndEffectorForce, "ee_force");
  for (const char* key : {"max_force_x_N", "max_force_y_N"}) {
    const double f = m[key].get<double>();
    EXPECT_TRUE(std::isfinite(f)) << key;
    EXPECT_GT(f, 0.0) << key;
  }
}

TEST(AnalysesTest, AllocBenchReportsEveryCaseAndTheFastSolverSolvesTheSolvableTrials) {
  AnalysisOptions o;
  o.trials = 20;
  const nlohmann::json m = RunInFreshDir(&RunAllocBench, "alloc_bench", o);
  ASSERT_EQ(m["cases"].size(), 15u);  // 3..7 links x (i), (ii), fast
  for (const auto& c : m["cases"]) {
    const double rate = c["success_rate"].get<double>();
    EXPECT_GE(rate, 0.0);
    EXPECT_LE(rate, 1.0);
  }
  ASSERT_EQ(m["feasibility"].size(), 5u);
  for (const auto& f : m["feasibility"]) EXPECT_EQ(f["fast_missed"].get<int>(), 0) << f["links"].get<int>() << " links";
  EXPECT_GT(m["ground3_p99_us"].get<double>(), 0.0);
}

// A failure reason may quote a log line: quotes, backslashes and control characters survive the
// round trip (the hand-made writer before nlohmann-json wrote them raw and broke the file); a
// number keeps 10 significant digits, one that is not finite is null.
TEST(MetricsWriterTest, QuotedTextAndNonFiniteNumbersGiveAValidFileThatReadsBack) {
  const auto path =
      std::filesystem::temp_directory_path() / ("delta_metrics_writer_" + std::to_string(::getpid()) + ".json");
  const std::string reason = "bridge said \"link down\" at C:\\port\n\ttwice";
  {
    MetricsWriter m(path.string());
    m.Text("failure", reason);
    m.Number("pi", 3.14159265358979);
    m.Number("lost", std::nan(""));
    m.Numbers("v", {1.0, INFINITY, -2.5});
  }
  std::ifstream f(path);
  const nlohmann::json j = nlohmann::json::parse(f);
  std::filesystem::remove(path);
  EXPECT_EQ(j["failure"].get<std::string>(), reason);
  EXPECT_EQ(j["pi"].get<double>(), 3.141592654);
  EXPECT_TRUE(j["lost"].is_null());
  ASSERT_EQ(j["v"].size(), 3u);
  EXPECT_TRUE(j["v"][1].is_null());
  EXPECT_EQ(j["v"][2].get<double>(), -2.5);
}

}  // namespace
}  // namespace delta::analysis
