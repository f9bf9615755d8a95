// The paper's integrated transport in the twin (config/scenes/transport.yaml: a 0.1 kg tool on
// the floor, a person's hand 1.8 m up by a ladder): the robot rolls to the tool, picks it up with
// the magnet, takes off, flies to the hand opening its joints, hands the tool over and lands; and
// a tool it cannot reach fails the mission with the reason, the robot ending on its frames,
// disarmed.
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "../component/host_fixture.hpp"
#include "metrics_file.hpp"
#include "test_domain.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;

TEST(TransportScenario, EveryPhaseInOrderTheToolOnTheMagnetUntilTheHandOverAt1p8Metres) {
  const std::string out = TempPath("transport");
  auto [rc, log] = RunCli({"scenario", "run", "transport", "--container", "--seed", "4", "--out", out}, 150s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("completed")) << m.text();
  const std::vector<std::string> phases = m.json()["phases"].get<std::vector<std::string>>();
  EXPECT_EQ(phases, (std::vector<std::string>{"roll_to_tool", "pick_up", "down", "take_off", "fly_to_hand", "hand_over",
                                              "back_away_and_land"}))
      << m.text();
  for (double d : m.json()["phase_durations_s"].get<std::vector<double>>()) EXPECT_LE(d, 60.0) << m.text();
  EXPECT_TRUE(m.Flag("tool_attached_until_handover")) << m.text();
  EXPECT_TRUE(m.Flag("tool_in_hand")) << "the twin's hand took it\n" << m.text();
  EXPECT_NEAR(m.Number("handover_height_m"), 1.8, 0.15) << m.text();
  EXPECT_LT(m.Number("handover_distance_m"), 0.15) << m.text();
  EXPECT_FALSE(m.Flag("force_landing")) << m.text();
  EXPECT_LE(m.Number("allocator_fallback_frac"), 0.01) << m.text();
  EXPECT_LT(m.Number("mean_ground_thrust_N"), m.Number("mean_flight_thrust_N")) << "the paper's energy argument\n"
                                                                                << m.text();
  EXPECT_LT(m.Number("max_thrust_N"), 26.5) << m.text();
}

// The tool 0.68 m to the side of the line the robot rolls along: refused before the roll with the
// reason, and the robot lies down and disarms.
TEST(TransportScenario, AToolOffTheRollingLineFailsWithTheReasonAndTheRobotEndsLyingDisarmed) {
  std::ifstream in(SourceDir() + "/config/scenes/transport.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string scene = TempPath("transport_far.yaml");
  std::ofstream(scene) << std::regex_replace(text.str(), std::regex("position_m: \\[1.75, -0.225"),
                                             "position_m: [1.75, -0.9");
  const std::string out = TempPath("transport_far");
  auto [rc, log] =
      RunCli({"scenario", "run", "transport", "--container", "--seed", "5", "--scene", scene, "--out", out}, 150s);
  EXPECT_NE(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_FALSE(m.Flag("completed")) << m.text();
  EXPECT_NE(m.Text("failure").find("roll_to_tool: the tool lies"), std::string::npos) << m.text();
  EXPECT_NE(m.Text("failure").find("to the side of the line the robot rolls along"), std::string::npos) << m.text();
  EXPECT_TRUE(m.Flag("ended_safe")) << m.text();
  EXPECT_EQ(m.Text("ended"), "lying on the frames, disarmed") << m.text();
}

}  // namespace
}  // namespace delta::testing
