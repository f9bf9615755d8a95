// The design analyses end to end on the library entry points (the CLI adds only the plots):
// each writes a metrics.json whose figures must hold the properties below. No timing is
// asserted (the figures that are times are reported, not tested).
#include "delta/analysis/analyses.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "delta/allocation/ground_allocation.hpp"
#include "delta/analysis/metrics_writer.hpp"
#include "delta/model/contact.hpp"
#include "delta/model/kinematics.hpp"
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
  // The flight sweep's maximum is over the configurations the allocation could hold (a quarter of
  // the sweep at least) and of the paper's order (5.4 Nm; 7.4 measured here, over another sweep).
  EXPECT_GE(m["flight_configurations_solved"].get<double>(), 0.25 * m["flight_configurations"].get<double>());
  EXPECT_NEAR(m["flight_required_Nm"].get<double>(), m["paper_flight_required_Nm"].get<double>(),
              0.5 * m["paper_flight_required_Nm"].get<double>());
}

TEST(AnalysesTest, PayloadGrowsWithTheGraspFriction) {
  const nlohmann::json m = RunInFreshDir(&RunPayload, "payload");
  const double mu05 = m["max_payload_kg"].get<double>(), mu1 = m["max_payload_kg_mu1"].get<double>();
  EXPECT_GE(mu1, mu05) << "a grasp with more friction holds no less";
  // Independent bound: the rotors at full thrust carry at most their sum less the robot's weight.
  const auto& d = ::delta::testing::DeltaRobot();
  double thrust = 0;
  for (const auto& l : d.links) thrust += l.rotor.max_thrust_N;
  EXPECT_GT(mu05, 0.1) << "the grasp holds something";
  EXPECT_LT(mu1, thrust / d.gravity_mps2 - d.total_mass_kg) << "more than the rotors can lift";
}

// The largest push of the tip along x, checked on its own configuration with the other
// formulation of the ground problem ((ii): the contact force substituted, a different set of
// unknowns and constraints): 95 % of the reported force is feasible there too, 120 % is not; and
// the reported maximum is the largest of the CSV's rows.
TEST(AnalysesTest, EndEffectorForceLimitHoldsInTheOtherFormulationOfTheGroundProblem) {
  const auto dir = std::filesystem::temp_directory_path() / ("delta_analysis_test_ee_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  AnalysisOptions o;
  o.out_dir = dir.string();
  ASSERT_EQ(RunEndEffectorForce(::delta::testing::DeltaRobot(), o), 0);
  std::ifstream mf(dir / "metrics.json");
  const nlohmann::json m = nlohmann::json::parse(mf);
  std::ifstream csv(dir / "ee_force.csv");
  std::string line;
  std::getline(csv, line);  // header: axis,q1,q2,pitch,ee_x_m,ee_y_m,ee_z_m,max_force_N
  double best = 0, q1 = 0, q2 = 0, pitch = 0;
  while (std::getline(csv, line)) {
    char axis = 0;
    double a, b, p, x, y, z, f;
    ASSERT_EQ(std::sscanf(line.c_str(), "%c,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &axis, &a, &b, &p, &x, &y, &z, &f), 8)
        << line;
    if (axis == 'x' && f > best) std::tie(best, q1, q2, pitch) = std::tuple(f, a, b, p);
  }
  std::filesystem::remove_all(dir);
  ASSERT_GT(best, 1.0) << "no configuration could push along x";
  EXPECT_NEAR(m["max_force_x_N"].get<double>(), best, 0.01) << "the metric is the CSV's largest x row";

  const auto& d = ::delta::testing::DeltaRobot();
  const int n = d.link_count();
  const Eigen::VectorXd phi = Eigen::VectorXd::Constant(n, M_PI / 2);
  model::Kinematics k(d);
  ComputeKinematics(d, k, Eigen::Vector2d(q1, q2), phi, M_PI / 2, pitch);
  const auto c = model::ComputeContactPoint(d, k);
  const size_t last = static_cast<size_t>(n - 1);
  const Eigen::Vector3d tip = k.R_CL[last] * Eigen::Vector3d(d.links.back().length_m, 0, 0) + k.p_CL_C[last];
  allocation::GroundSlsqp other(n, allocation::GroundFormulation::kSubstitutedContactForce);
  auto feasible = [&](double force) {
    const allocation::ExternalForce e{n - 1, tip, -force * Eigen::Vector3d::UnitX()};
    const auto p =
        allocation::MakeGroundProblem(d, k, c, Eigen::Vector3d::Zero(), phi, allocation::GroundWeights{}, true, {e});
    return other.Solve(p, Eigen::VectorXd::Constant(n, 6.0), phi).ok;
  };
  EXPECT_TRUE(feasible(0.95 * best)) << best << " N at q = (" << q1 << ", " << q2 << "), pitch " << pitch;
  EXPECT_FALSE(feasible(1.2 * best)) << best << " N at q = (" << q1 << ", " << q2 << "), pitch " << pitch;
}

TEST(AnalysesTest, AllocBenchReportsEveryCaseAndTheFastSolverSolvesTheSolvableTrials) {
  AnalysisOptions o;
  o.trials = 20;
  const nlohmann::json m = RunInFreshDir(&RunAllocBench, "alloc_bench", o);
  ASSERT_EQ(m["cases"].size(), 15u);  // 3..7 links x (i), (ii), fast
  // Per link count, the fast solver succeeds wherever an SLSQP formulation does (fast_missed 0),
  // so its success rate is at least theirs.
  std::map<int, std::map<std::string, double>> rate;
  for (const auto& c : m["cases"])
    rate[c["links"].get<int>()][c["solver"].get<std::string>()] = c["success_rate"].get<double>();
  ASSERT_EQ(rate.size(), 5u);
  for (const auto& [links, r] : rate) {
    ASSERT_EQ(r.size(), 3u) << links << " links";
    EXPECT_GE(r.at("fast sequential"), std::max(r.at("(i) slsqp"), r.at("(ii) slsqp"))) << links << " links";
  }
  ASSERT_EQ(m["feasibility"].size(), 5u);
  for (const auto& f : m["feasibility"]) EXPECT_EQ(f["fast_missed"].get<int>(), 0) << f["links"].get<int>() << " links";
  // Demands beyond the limits go down the whole chain: most are eased, each trial is counted once.
  const auto& e = m["excess_demand"];
  EXPECT_EQ(e["eased"].get<int>() + e["met_in_full"].get<int>() + e["failed"].get<int>(), o.trials);
  EXPECT_GT(e["eased"].get<int>(), o.trials / 2) << e.dump();
  EXPECT_GT(e["p99_us"].get<double>(), 0.0);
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
