// Scenario: the flight stack in the SIL twin, five processes from a bringup file, driven through
// the supervisor exactly as a user would: arm, take off to 0.8 m, hover, land.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "delta/runtime/topic.hpp"
#include "../component/host_fixture.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;

std::string UniqueBringup() {
  std::ifstream in(SourceDir() + "/bringup/sil_flight.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = std::regex_replace(ss.str(), std::regex("/tmp/delta_spinal_flight"), TempPath("flight_pty"));
  // Relative params/config paths in the file resolve against its directory: keep it beside the original.
  const std::string path = SourceDir() + "/bringup/.test_sil_flight_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

msg::ModeState WaitState(runtime::Reader<msg::ModeState>& r, delta_msg_FlightState want, std::chrono::milliseconds timeout) {
  msg::ModeState s{};
  WaitFor([&] { return r.TakeLatest(s) && s.flight_state == want; }, timeout);
  return s;
}

TEST(HoverScenario, ArmTakeoffHoverAndLandInTheSilTwin) {
  const std::string bringup = UniqueBringup();
  ChildProcess launch({BinDir() + "/delta", "launch", bringup, "--all-local", "--duration", "60", "--domain", std::to_string(TestDomainId()),
                       "--partition", TestDds().partition},
                      TempPath("hover_launch.log"));
  runtime::Participant p(TestDds(), {"scenario", ""});
  runtime::Reader<msg::RobotState> state(p, msg::topic::kRobotState, runtime::QosClass::kStream);
  runtime::Reader<msg::ModeState> mode(p, msg::topic::kModeState, runtime::QosClass::kLatched);
  runtime::Writer<msg::ModeCommand> cmd(p, msg::topic::kModeCommand, runtime::QosClass::kRequest);
  msg::RobotState s{};
  ASSERT_TRUE(WaitFor([&] { return state.TakeLatest(s) && s.valid; }, 20s)) << launch.Log();
  ASSERT_TRUE(WaitFor([&] { return cmd.matched() > 0; }, 10s));
  std::this_thread::sleep_for(1500ms);  // the twin starts 0.6 m up and settles on the ground first
  ASSERT_TRUE(WaitFor([&] { return state.TakeLatest(s); }, 2s));
  const double x0 = s.p_WC_m[0], y0 = s.p_WC_m[1], z0 = s.p_WC_m[2];
  auto request = [&](delta_msg_ModeCommandKind k, uint32_t id) {
    msg::ModeCommand c{};
    c.request_id = id;
    c.kind = k;
    cmd.Write(c);
  };
  request(delta_msg_CMD_ARM, 1);
  EXPECT_EQ(WaitState(mode, delta_msg_FS_ARM_ON, 5s).flight_state, delta_msg_FS_ARM_ON);
  request(delta_msg_CMD_TAKEOFF, 2);
  const auto hover = WaitState(mode, delta_msg_FS_HOVER, 20s);
  ASSERT_EQ(hover.flight_state, delta_msg_FS_HOVER) << hover.last_transition_reason << "\n" << launch.Log();
  // Hover 3 s: the CoG stays at the takeoff height.
  double sum = 0;
  int n = 0;
  const auto until = std::chrono::steady_clock::now() + 3s;
  while (std::chrono::steady_clock::now() < until) {
    if (state.TakeLatest(s)) {
      sum += std::pow(s.p_WC_m[2] - (z0 + 0.8), 2) + std::pow(s.p_WC_m[0] - x0, 2) + std::pow(s.p_WC_m[1] - y0, 2);
      ++n;
    }
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_GT(n, 50);
  const double rms = std::sqrt(sum / n);
  RecordProperty("hover_pos_rms_m", std::to_string(rms));
  std::printf("hover position RMS %.4f m over %d samples\n", rms, n);
  EXPECT_LT(rms, 0.1);
  request(delta_msg_CMD_LAND, 3);
  const auto off = WaitState(mode, delta_msg_FS_ARM_OFF, 20s);
  EXPECT_EQ(off.flight_state, delta_msg_FS_ARM_OFF) << off.last_transition_reason;
  EXPECT_STREQ(off.last_transition_reason, "landed: motors stopped");
  launch.Signal(SIGTERM);
  launch.Wait(15s);
  std::remove(bringup.c_str());
}

}  // namespace
}  // namespace delta::testing

namespace delta::testing {
namespace {

TEST(MocapLossScenario, SupervisorForceLandsBeforeTheBoardFailsafe) {
  const std::string out = TempPath("mocap_loss");
  auto [rc, log] = RunCli({"scenario", "run", "failsafe_mocap_loss", "--out", out}, 120s);
  EXPECT_EQ(rc, 0) << log;
  std::ifstream f(out + "/metrics.json");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string m = ss.str();
  EXPECT_NE(m.find("\"landed\": true"), std::string::npos) << m;
  const auto at = m.find("\"reaction_s\": ");
  ASSERT_NE(at, std::string::npos) << m;
  const double reaction = std::stod(m.substr(at + 14));
  EXPECT_GT(reaction, 0.45) << "the estimator's 0.5 s mocap timeout";
  EXPECT_LT(reaction, 0.8) << "well before the board's own failsafe";
}

}  // namespace
}  // namespace delta::testing
