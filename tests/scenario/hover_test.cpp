// Scenario: the flight stack in the SIL twin, five processes from a bringup file, driven through
// the supervisor exactly as a user would: arm, take off to 0.8 m, hover, land.
#include <gtest/gtest.h>
#include <signal.h>

#include <array>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "delta/runtime/topic.hpp"
#include "private_bringup.hpp"
#include "../component/host_fixture.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;


msg::ModeState WaitState(runtime::Reader<msg::ModeState>& r, delta_msg_FlightState want, std::chrono::milliseconds timeout) {
  msg::ModeState s{};
  WaitFor([&] { return r.TakeLatest(s) && s.flight_state == want; }, timeout);
  return s;
}

// The five-process flight stack on this test's domain, flown up to HOVER through the supervisor.
class FlyingStack {
 public:
  FlyingStack()
      : bringup_(SourceDir() + "/bringup/sil_flight.yaml", "/tmp/delta_spinal_flight", TempPath("flight_pty"), "test_" + std::to_string(getpid())),
        launch({BinDir() + "/delta", "launch", bringup_.path(), "--all-local", "--duration", "60", "--domain", std::to_string(TestDomainId()),
                "--partition", TestDds().partition},
               TempPath("hover_launch.log")),
        p_(TestDds(), {"scenario", ""}),
        state(p_, msg::topic::kRobotState, runtime::QosClass::kStream),
        mode(p_, msg::topic::kModeState, runtime::QosClass::kLatched),
        cmd_(p_, msg::topic::kModeCommand, runtime::QosClass::kRequest) {}
  ~FlyingStack() {
    launch.Signal(SIGTERM);
    launch.Wait(15s);
  }
  void Request(delta_msg_ModeCommandKind k) {
    msg::ModeCommand c{};
    c.request_id = ++request_id_;
    c.kind = k;
    cmd_.Write(c);
  }
  // Waits for the stack, records the start position on the ground, arms and takes off to HOVER.
  void ArmAndTakeOff() {
    msg::RobotState s{};
    ASSERT_TRUE(WaitFor([&] { return state.TakeLatest(s) && s.valid && s.health == delta_msg_EST_OK; }, 20s)) << launch.Log();
    ASSERT_TRUE(WaitFor([&] { return cmd_.matched() > 0; }, 10s));
    std::this_thread::sleep_for(1500ms);  // the twin starts 0.6 m up and settles on the ground first
    ASSERT_TRUE(WaitFor([&] { return state.TakeLatest(s); }, 2s));
    start = {s.p_WC_m[0], s.p_WC_m[1], s.p_WC_m[2]};
    Request(delta_msg_CMD_ARM);
    EXPECT_EQ(WaitState(mode, delta_msg_FS_ARM_ON, 5s).flight_state, delta_msg_FS_ARM_ON);
    Request(delta_msg_CMD_TAKEOFF);
    const auto hover = WaitState(mode, delta_msg_FS_HOVER, 20s);
    ASSERT_EQ(hover.flight_state, delta_msg_FS_HOVER) << hover.last_transition_reason << "\n" << launch.Log();
  }

 private:
  tools::PrivateBringup bringup_;

 public:
  ChildProcess launch;

 private:
  runtime::Participant p_;

 public:
  runtime::Reader<msg::RobotState> state;
  runtime::Reader<msg::ModeState> mode;
  std::array<double, 3> start{};

 private:
  runtime::Writer<msg::ModeCommand> cmd_;
  uint32_t request_id_ = 0;
};

TEST(HoverScenario, ArmTakeoffHoverAndLandInTheSilTwin) {
  FlyingStack stack;
  ASSERT_NO_FATAL_FAILURE(stack.ArmAndTakeOff());
  auto& state = stack.state;
  msg::RobotState s{};
  const auto [x0, y0, z0] = stack.start;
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
  stack.Request(delta_msg_CMD_LAND);
  const auto off = WaitState(stack.mode, delta_msg_FS_ARM_OFF, 20s);
  EXPECT_EQ(off.flight_state, delta_msg_FS_ARM_OFF) << off.last_transition_reason;
  EXPECT_STREQ(off.last_transition_reason, "landed: motors stopped");
}

// A dead component in flight: kill -9 the flight allocator's process while hovering. The
// supervisor must see its command stream go stale, force-land, and stop the motors on the ground.
TEST(AllocatorDeathScenario, KillingTheFlightAllocatorInHoverForceLandsAndDisarms) {
  FlyingStack stack;
  ASSERT_NO_FATAL_FAILURE(stack.ArmAndTakeOff());
  std::smatch m;
  const std::string log = stack.launch.Log();
  ASSERT_TRUE(std::regex_search(log, m, std::regex("started 'flight' \\(pid ([0-9]+)\\)"))) << log;
  const auto killed_at = std::chrono::steady_clock::now();
  ASSERT_EQ(kill(static_cast<pid_t>(std::stoi(m[1])), SIGKILL), 0);
  const auto landing = WaitState(stack.mode, delta_msg_FS_FORCE_LANDING, 2s);
  const double reaction_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();
  ASSERT_EQ(landing.flight_state, delta_msg_FS_FORCE_LANDING) << landing.last_transition_reason;
  EXPECT_STREQ(landing.last_transition_reason, "failsafe: flight allocator command stale");
  EXPECT_LT(reaction_s, 0.5) << "the allocator's command max_age is 100 ms; the board's own failsafe is 500 ms";
  RecordProperty("allocator_death_reaction_s", std::to_string(reaction_s));
  const auto off = WaitState(stack.mode, delta_msg_FS_ARM_OFF, 20s);
  EXPECT_EQ(off.flight_state, delta_msg_FS_ARM_OFF) << off.last_transition_reason << "\n" << stack.launch.Log();
  EXPECT_STREQ(off.last_transition_reason, "force landing finished: at rest");
  msg::RobotState s{};
  ASSERT_TRUE(WaitFor([&] { return stack.state.TakeLatest(s); }, 2s));
  EXPECT_LT(s.p_WC_m[2], stack.start[2] + 0.1) << "on the ground";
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
