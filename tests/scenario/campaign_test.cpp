// Seed campaigns: each mission over a few seeds no other test uses (the twin's per-seed mass,
// CoG, motor spread and start pose, twin/perturbation.hpp) ends on the ground disarmed within the
// flight envelope; the campaign tool groups failures and refuses bad seed lists; and the landing
// that failed at 7b1c6e1 (hover, seed 102: the gimbals turned by pi on the floor and pressed the
// robot down at ~57 N) now completes.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "../component/host_fixture.hpp"
#include "metrics_file.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;

std::string Read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct CampaignCase {
  const char* scenario;
  const char* seeds;
};

class SeedCampaign : public ::testing::TestWithParam<CampaignCase> {};

TEST_P(SeedCampaign, EverySeedEndsOnTheGroundDisarmedWithinTheEnvelope) {
  const std::string out = TempPath(std::string("campaign_") + GetParam().scenario);
  // Two runs at a time (domains d and d + 1): lockstep runs give the same numbers under load, and
  // the five runs are a quarter of the CI's scenario time one after the other.
  auto [rc, log] = RunCli({"scenario", "campaign", GetParam().scenario, "--seeds", GetParam().seeds, "--container",
                           "--jobs", "2", "--out", out},
                          190s);
  const std::string summary = Read(out + "/summary.md");
  EXPECT_EQ(rc, 0) << log << "\n" << summary;
  EXPECT_NE(summary.find("succeeded 5 of 5 (100.0 %)"), std::string::npos) << summary;
  const MetricsFile json(out + "/summary.json");
  EXPECT_EQ(json.Number("success_rate"), 1.0) << json.text();
  EXPECT_TRUE(json.json().contains("failures") && json.json()["failures"].empty()) << json.text();
}

INSTANTIATE_TEST_SUITE_P(
    Missions, SeedCampaign,
    ::testing::Values(CampaignCase{"hover", "1001-1005"}, CampaignCase{"circle", "1011-1015"},
                      CampaignCase{"aerial_transform", "1021-1025"}, CampaignCase{"failsafe_mocap_loss", "1031-1035"},
                      CampaignCase{"air_ground", "1041-1045"}, CampaignCase{"stand_up", "1051-1055"},
                      CampaignCase{"grasp_flight", "1061-1065"}, CampaignCase{"transport", "1071-1075"}),
    [](const auto& info) { return std::string(info.param.scenario); });

// The failing case found with the campaign tool at 7b1c6e1, replayed on the same robot and noise.
TEST(LandingRegression, HoverSeed102TouchesDownRampsToIdleAndDisarms) {
  const std::string out = TempPath("hover_102");
  auto [rc, log] =
      RunCli({"scenario", "run", "hover", "--seed", "102", "--container", "--nominal", "--out", out}, 150s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("completed")) << m.text();
  EXPECT_EQ(m.Number("landings"), 1.0) << m.text();
  EXPECT_LE(m.Number("max_downward_thrust_N"), 0.5) << m.text();
  EXPECT_LE(m.Number("max_vectoring_step_rad"), 12.5 * 0.01 + 1e-9) << m.text();
  EXPECT_LE(m.Number("takeoff_overshoot_m"), 0.05) << m.text();
  EXPECT_NEAR(m.Number("touchdown_to_disarm_s"), 1.0, 0.05) << "the thrust ramp to idle\n" << m.text();
  EXPECT_LT(m.Number("landing_time_s"), 6.0) << "0.8 m at 0.3 m/s and the touchdown check\n" << m.text();
}

TEST(CampaignTool, BadSeedListsAreRefusedNamingTheArgument) {
  auto [rc1, log1] = RunCli({"scenario", "campaign", "hover", "--seeds", "9-3"});
  EXPECT_EQ(rc1, 2) << log1;
  EXPECT_NE(log1.find("--seeds '9-3': the range is empty (3 < 9)"), std::string::npos) << log1;
  auto [rc2, log2] = RunCli({"scenario", "campaign", "hover", "--seeds", "1-x"});
  EXPECT_EQ(rc2, 2) << log2;
  EXPECT_NE(log2.find("--seeds '1-x': 'x' is not a seed"), std::string::npos) << log2;
  auto [rc3, log3] = RunCli({"scenario", "campaign", "hover", "--seeds", ""});
  EXPECT_EQ(rc3, 2) << log3;
  EXPECT_NE(log3.find("--seeds is empty"), std::string::npos) << log3;
  auto [rc4, log4] = RunCli({"scenario", "campaign", "hover"});
  EXPECT_EQ(rc4, 2) << log4;
  EXPECT_NE(log4.find("--seeds A-B (or A,B,C) is required"), std::string::npos) << log4;
}

// Runs that fail are counted, grouped by reason with their seeds, and make the campaign fail.
TEST(CampaignTool, FailuresAreGroupedBySeedAndExitNonZero) {
  const std::string out = TempPath("campaign_failing");
  auto [rc, log] = RunCli({"scenario", "campaign", "no_such_mission", "--seeds", "4,7", "--out", out}, 60s);
  EXPECT_EQ(rc, 1) << log;
  EXPECT_NE(log.find("FAILED: 2 seed(s) failed; they are listed by reason in " + out + "/summary.md"),
            std::string::npos)
      << log;
  const std::string summary = Read(out + "/summary.md");
  EXPECT_NE(summary.find("succeeded 0 of 2"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| 4 7 |"), std::string::npos) << "one reason, both seeds\n" << summary;
}

}  // namespace
}  // namespace delta::testing
