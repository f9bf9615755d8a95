// The fault-drill matrix (tools/scenario/drill_table.hpp, README "Fault drills"): each
// onboard process killed (SIGKILL, restarted by robot.yaml's policy) or hung for 1 s
// (SIGSTOP/SIGCONT) in take-off, hover, landing, standing and rolling, in real time on its own
// seed. Every cell ends as the table says, disarmed on the floor with the board and the host
// agreeing (the twin's ground truth), no rotor above idle more than 2 s after touchdown, the
// failsafe within the table's reaction time.
#include <gtest/gtest.h>

#include "../component/host_fixture.hpp"
#include "metrics_file.hpp"
#include "scenario/drill_table.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;
using tools::DrillCell;

class FaultDrill : public ::testing::TestWithParam<DrillCell> {};

TEST_P(FaultDrill, EndsAsTheTableSaysDisarmedOnTheFloorWithHostAndBoardAgreeing) {
  const DrillCell cell = GetParam();
  const auto cells = tools::AllDrillCells();
  const auto index = std::find_if(cells.begin(), cells.end(),
                                  [&](const DrillCell& c) { return tools::DrillName(c) == tools::DrillName(cell); }) -
                     cells.begin();
  const std::string seed = std::to_string(4000 + index);  // a seed of its own, not one the missions were tuned on
  const std::string out = TempPath("drill_" + std::to_string(index));
  auto [rc, log] =
      RunCli({"scenario", "run", "drill", "--drill", tools::DrillName(cell), "--seed", seed, "--out", out}, 150s);
  const MetricsFile m(out + "/metrics.json");
  const auto expected = tools::ExpectedOutcome(cell);
  EXPECT_EQ(rc, 0) << "seed " << seed << "\n" << log.substr(log.size() > 6000 ? log.size() - 6000 : 0);
  EXPECT_EQ(m.Text("outcome"), tools::OutcomeName(expected.outcome)) << m.text();
  EXPECT_TRUE(m.Flag("host_and_board_agree")) << m.text();
  EXPECT_TRUE(m.Flag("on_floor")) << m.text();
  EXPECT_LE(m.Number("thrust_above_idle_after_touchdown_s"), 2.0) << m.text();
  if (expected.outcome == tools::DrillOutcome::kSafe) {
    EXPECT_LE(m.Number("reaction_s"), expected.max_reaction_s) << m.text();
  }
}

INSTANTIATE_TEST_SUITE_P(Matrix, FaultDrill, ::testing::ValuesIn(tools::AllDrillCells()), [](const auto& info) {
  std::string n = tools::DrillName(info.param);
  std::replace(n.begin(), n.end(), ':', '_');
  return n;
});

// The bridge as sil_flight.yaml shipped it before the drills (required, no restart policy),
// killed in HOVER: the launcher shuts down, but first its safe stop starts the bridge once more,
// lands through it and disarms (it had stopped every process in flight, the board left alone).
TEST(FaultDrillAsShipped, ARequiredBridgeWithoutRestartsKilledInHoverStillEndsDisarmed) {
  const std::string out = TempPath("drill_no_restart");
  auto [rc, log] = RunCli(
      {"scenario", "run", "drill", "--drill", "bridge:kill:hover", "--no-restart", "--seed", "4101", "--out", out},
      150s);
  const MetricsFile m(out + "/metrics.json");
  EXPECT_EQ(rc, 0) << log.substr(log.size() > 6000 ? log.size() - 6000 : 0);
  EXPECT_NE(log.find("safe stop: starting 'bridge' once more"), std::string::npos)
      << log.substr(log.size() > 6000 ? log.size() - 6000 : 0);
  EXPECT_TRUE(m.Flag("host_and_board_agree")) << m.text();
  EXPECT_LE(m.Number("thrust_above_idle_after_touchdown_s"), 2.0) << m.text();
}

// Stopping the launcher (SIGTERM, as Ctrl-C or systemd) while hovering lands the robot through
// the supervisor and stops the processes only once the board has acknowledged ARM_OFF (the twin's
// truth: disarmed before the simulator went away).
TEST(LauncherSafeStop, SigtermWhileHoveringLandsAndDisarmsBeforeTheStackStops) {
  const std::string out = TempPath("safe_stop");
  auto [rc, log] = RunCli({"scenario", "run", "safe_stop", "--seed", "4100", "--out", out}, 150s);
  const MetricsFile m(out + "/metrics.json");
  EXPECT_EQ(rc, 0) << log.substr(log.size() > 6000 ? log.size() - 6000 : 0);
  EXPECT_LE(m.Number("land_after_signal_s"), 0.5) << m.text();
  EXPECT_TRUE(m.Flag("board_disarmed_before_exit")) << m.text();
  EXPECT_EQ(m.Number("launcher_exit_code"), 0.0) << m.text();
  EXPECT_LT(m.Number("board_disarmed_after_signal_s"), m.Number("launcher_exit_after_signal_s")) << m.text();
}

}  // namespace
}  // namespace delta::testing
