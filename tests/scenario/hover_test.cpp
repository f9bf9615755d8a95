// Scenario: the flight stack in the SIL twin, five processes from a bringup file, driven through
// the supervisor exactly as a user would: arm, take off to 0.8 m, hover, land.
#include <array>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <signal.h>

#include "../component/host_fixture.hpp"
#include "delta/runtime/topic.hpp"
#include "metrics_file.hpp"
#include "private_bringup.hpp"
#include "scenario/scenario_result.hpp"
#include "seeded_runs.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;

msg::ModeState WaitState(runtime::Reader<msg::ModeState>& r, delta_msg_FlightState want,
                         std::chrono::milliseconds timeout) {
  msg::ModeState s{};
  WaitFor([&] { return r.TakeLatest(s) && s.flight_state == want; }, timeout);
  return s;
}

// The five-process flight stack on this test's domain, flown up to HOVER through the supervisor.
class FlyingStack {
 public:
  FlyingStack()
      : bringup_(SourceDir() + "/bringup/sil_flight.yaml", "/tmp/delta_spinal_flight", TempPath("flight_pty"),
                 "test_" + std::to_string(getpid())),
        launch({BinDir() + "/delta", "launch", bringup_.path(), "--all-local", "--duration", "60", "--domain",
                std::to_string(TestDomainId()), "--partition", TestDds().partition},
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
    ASSERT_TRUE(WaitFor([&] { return state.TakeLatest(s) && s.valid && s.health == delta_msg_EST_OK; }, 20s))
        << launch.Log();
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

// `delta scenario run hover` as a user runs it: the metrics file says it flew and landed.
TEST(HoverScenario, ArmTakeoffHoverTwentySecondsAndLand) {
  const std::string out = TempPath("hover");
  auto [rc, log] = RunCli({"scenario", "run", "hover", "--nominal", "--out", out}, 150s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("landed")) << m.text();
  const Eigen::Vector3d pos = m.Vector("pos_rms_m"), att = m.Vector("att_rms_rad");
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(pos[k], 0.05) << "axis " << k << "\n" << m.text();
    EXPECT_LT(att[k], 0.02) << "axis " << k << "\n" << m.text();
  }
  EXPECT_GT(m.Number("hover_seconds"), 19.0);
  EXPECT_LT(m.Number("max_thrust_N"), 26.5);
  EXPECT_GT(m.Number("chain_latency_samples"), 1000) << "the bridge measured the control chain";
  EXPECT_GT(m.Number("allocation_p99_us"), 0.0);
  RecordProperty("hover_pos_rms_m", std::to_string(pos.norm()));
}

// The paper's circle experiment, in lockstep simulated time (reproducible, immune to a busy
// machine), on the nominal (calibrated) robot as the paper's; targets are the paper's RMS errors
// on every axis. The perturbed robots of the seed campaigns are reported apart.
TEST(CircleScenario, TracksTheCcwCircleNoWorseThanThePaper) {
  const std::string out = TempPath("circle");
  auto [rc, log] = RunCli({"scenario", "run", "circle", "--lockstep", "--nominal", "--out", out}, 170s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  const Eigen::Vector3d pos = m.Vector("pos_rms_m"), att = m.Vector("att_rms_rad");
  const Eigen::Vector3d paper_pos(0.0466, 0.0478, 0.0209), paper_att(0.0154, 0.00057, 0.0411);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(pos[k], paper_pos[k]) << "axis " << k << "\n" << m.text();
    EXPECT_LE(att[k], paper_att[k]) << "axis " << k << "\n" << m.text();
  }
  EXPECT_NEAR(m.Number("distance_m"), 2 * M_PI * 0.75, 0.05) << "one full lap measured";
  EXPECT_GT(m.Number("energy_per_m_J"), 0.0);
  EXPECT_TRUE(m.Flag("landed")) << m.text();
}

// Lockstep simulated time makes a multi-process run reproducible: the same seed twice gives the
// same trajectory, byte for byte, and the same metrics (except the wall-clock ones) — also when
// the second run has the whole stack inside the simulator's process (bringup/sim_container.yaml).
TEST(LockstepScenario, SameSeedGivesIdenticalMetricsAndTrajectoryInEitherDeployment) {
  SeededRun runs[2];
  for (int run = 0; run < 2; ++run) {
    const std::string out = TempPath("hover_lockstep_" + std::to_string(run));
    tools::ScenarioOptions o;
    o.seed = 7;
    o.lockstep = true;
    o.container = run == 1;
    const tools::ScenarioResult r = tools::RunScenario("hover", TestDds(), out, o);
    ASSERT_TRUE(r.passed) << r.failure;
    runs[run] = ReadSeededRun(out, "hover.csv");
  }
  EXPECT_EQ(runs[0].simulated_metrics.value("landed", false), true) << runs[0].simulated_metrics.dump(2);
  ExpectIdenticalRuns(runs[0], runs[1], 7, "the trajectories");
}

// A dead component in flight: kill -9 one process of the stack while hovering. The supervisor
// must notice (its input goes stale), force-land, and stop the motors on the ground.
struct DeathCase {
  const char* process;
  const char* reaction;  // FORCE_LANDING reason
  const char* finish;    // ARM_OFF reason
};

void PrintTo(const DeathCase& c, std::ostream* os) { *os << c.process; }

class ComponentDeathScenario : public ::testing::TestWithParam<DeathCase> {};

TEST_P(ComponentDeathScenario, KillingAComponentInHoverForceLandsAndDisarms) {
  FlyingStack stack;
  ASSERT_NO_FATAL_FAILURE(stack.ArmAndTakeOff());
  std::smatch m;
  const std::string log = stack.launch.Log();
  ASSERT_TRUE(
      std::regex_search(log, m, std::regex(std::string("started '") + GetParam().process + "' \\(pid ([0-9]+)\\)")))
      << log;
  const auto killed_at = std::chrono::steady_clock::now();
  ASSERT_EQ(kill(static_cast<pid_t>(std::stoi(m[1])), SIGKILL), 0);
  const auto landing = WaitState(stack.mode, delta_msg_FS_FORCE_LANDING, 2s);
  const double reaction_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();
  ASSERT_EQ(landing.flight_state, delta_msg_FS_FORCE_LANDING) << landing.last_transition_reason;
  EXPECT_STREQ(landing.last_transition_reason, GetParam().reaction);
  EXPECT_LT(reaction_s, 0.7) << "stale inputs are detected within their max_age (100 ms command, 500 ms state), before "
                                "the board's 500 ms failsafe matters";
  RecordProperty(std::string(GetParam().process) + "_death_reaction_s", std::to_string(reaction_s));
  const auto off = WaitState(stack.mode, delta_msg_FS_ARM_OFF, 20s);
  EXPECT_EQ(off.flight_state, delta_msg_FS_ARM_OFF) << off.last_transition_reason << "\n" << stack.launch.Log();
  // ARM_OFF is what the supervisor commands; until the board acknowledges it the state says so.
  msg::ModeState confirmed = off;
  WaitFor(
      [&] {
        stack.mode.TakeLatest(confirmed);
        return confirmed.board_arm == delta_msg_BOARD_DISARMED;
      },
      3s);
  EXPECT_EQ(confirmed.board_arm, delta_msg_BOARD_DISARMED) << confirmed.last_transition_reason;
  // "(IMU)" is appended when the restarted estimator is not healthy yet at touchdown.
  EXPECT_EQ(std::string(confirmed.last_transition_reason).rfind(GetParam().finish, 0), 0u)
      << confirmed.last_transition_reason;
}

INSTANTIATE_TEST_SUITE_P(
    All, ComponentDeathScenario,
    ::testing::Values(
        DeathCase{"flight", "failsafe: flight allocator command stale", "force landing finished: at rest"},
        // The allocator's robot-state input (100 ms) goes stale before the supervisor's (500 ms);
        // the estimator is restarted (robot.yaml's policy), usually healthy again by touchdown.
        DeathCase{"estimator",
                  "failsafe: flight allocator publishes its safe value (its inputs are stale or it failed)",
                  "force landing finished: at rest"}),
    [](const auto& info) { return std::string(info.param.process); });

}  // namespace
}  // namespace delta::testing

namespace delta::testing {
namespace {

TEST(MocapLossScenario, SupervisorForceLandsBeforeTheBoardFailsafe) {
  const std::string out = TempPath("mocap_loss");
  auto [rc, log] = RunCli({"scenario", "run", "failsafe_mocap_loss", "--out", out}, 120s);
  EXPECT_EQ(rc, 0) << log;
  const MetricsFile metrics(out + "/metrics.json");
  EXPECT_TRUE(metrics.Flag("landed")) << metrics.text();
  const double reaction = metrics.Number("reaction_s");
  EXPECT_GT(reaction, 0.45) << "the estimator's 0.5 s mocap timeout";
  EXPECT_LT(reaction, 0.8) << "well before the board's own failsafe";
}

}  // namespace
}  // namespace delta::testing
