// Ground scenarios in lockstep: the flight stack plus the ground allocator in the SIL twin,
// driven through the supervisor as a user would.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../component/host_fixture.hpp"
#include "metrics_file.hpp"
#include "seeded_runs.hpp"

namespace delta::testing {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

// Runs `scenario` with `seed` twice, the second time with the stack inside the simulator's process
// (its container bringup); `out` gets the two run folders.
void RunInBothDeployments(const std::string& scenario, int seed, std::chrono::seconds timeout, std::string (&out)[2]) {
  for (int run = 0; run < 2; ++run) {
    out[run] = TempPath(scenario + "_seed_" + std::to_string(run));
    std::vector<std::string> args = {"scenario", "run", scenario, "--seed", std::to_string(seed), "--out", out[run]};
    if (run == 1) args.push_back("--container");
    auto [rc, log] = RunCli(args, timeout);
    ASSERT_EQ(rc, 0) << log;
  }
}

// Lying flat, `stand`: the robot reaches the vertical with both profiles, and the minimum-jerk
// profile is followed more closely than the linear one (the paper: ~1 s against up to 3 s).
TEST(StandUpScenario, StandsWithBothProfilesAndMinimumJerkLagsLess) {
  double delay[2] = {NAN, NAN};
  const char* profiles[2] = {"min_jerk", "linear"};
  for (int k = 0; k < 2; ++k) {
    const std::string out = TempPath(std::string("stand_up_") + profiles[k]);
    auto [rc, log] = RunCli({"scenario", "run", "stand_up", "--profile", profiles[k], "--out", out}, 120s);
    ASSERT_EQ(rc, 0) << log;
    const MetricsFile m(out + "/metrics.json");
    EXPECT_TRUE(m.Flag("stood")) << m.text();
    EXPECT_NEAR(m.Number("final_roll_rad"), M_PI / 2, 0.05) << m.text();
    EXPECT_LT(m.Number("overshoot_rad"), 0.2) << m.text();
    EXPECT_LT(m.Number("max_thrust_N"), 26.5) << m.text();
    EXPECT_LT(m.Number("allocation_fallbacks"), 5.0) << "the exact solver serves (almost) every tick\n" << m.text();
    EXPECT_GT(m.Number("ground_commands"), 500.0) << m.text();
    EXPECT_LE(m.Number("max_friction_ratio"), m.Number("friction_mu") + 1e-6)
        << "inside the friction pyramid on every command\n"
        << m.text();
    EXPECT_LE(m.Number("max_constraint_violation"), 1e-6) << m.text();
    delay[k] = m.Number("max_delay_s");
    RecordProperty(std::string("max_delay_s_") + profiles[k], std::to_string(delay[k]));
  }
  EXPECT_LT(delay[0], delay[1]) << "min-jerk " << delay[0] << " s, linear " << delay[1] << " s";
}

// The paper's straight rolling: 0.25 m/s with about 0.1 rad of roll tracking error, no position
// feedback.
TEST(RollStraightScenario, RollsAtAQuarterMetrePerSecondWithinTheRollErrorOfThePaper) {
  const std::string out = TempPath("roll_straight");
  auto [rc, log] = RunCli({"scenario", "run", "roll_straight", "--out", out}, 150s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("completed")) << m.text();
  EXPECT_GE(m.Number("speed_mps"), 0.25) << m.text();
  EXPECT_LE(m.Number("roll_err_rms_rad"), 0.1) << m.text();
  EXPECT_GT(m.Number("distance_m"), 2.0) << m.text();
  EXPECT_LT(std::abs(m.Number("slip_ratio")), 0.05) << m.text();
  EXPECT_GT(m.Number("energy_per_m_J"), 0.0) << m.text();
  EXPECT_LT(m.Number("allocation_fallbacks"), 5.0) << m.text();
  EXPECT_LE(m.Number("max_friction_ratio"), m.Number("friction_mu") + 1e-6) << m.text();
  EXPECT_LE(m.Number("max_constraint_violation"), 1e-6) << m.text();
}

// Lockstep: the same seed gives the same ground run, metric for metric and sample for sample, also
// with the stack inside the simulator's process (bringup/sim_ground_container.yaml) the second time.
TEST(StandUpScenario, SameSeedGivesIdenticalMetricsAndProfileInEitherDeployment) {
  std::string out[2];
  ASSERT_NO_FATAL_FAILURE(RunInBothDeployments("stand_up", 5, 120s, out));
  ExpectIdenticalRuns(ReadSeededRun(out[0], "stand_up.csv"), ReadSeededRun(out[1], "stand_up.csv"), 5,
                      "the stand-up profiles");
}

// Steering by yaw rate on a CCW circle of 0.75 m: the paper's path error stays within 0.2 m.
TEST(RollCircleScenario, FollowsTheCircleWithinThePapersPathError) {
  const std::string out = TempPath("roll_circle");
  auto [rc, log] = RunCli({"scenario", "run", "roll-circle", "--out", out}, 150s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("completed")) << m.text();
  EXPECT_LE(m.Number("path_err_max_m"), 0.2) << m.text();
  EXPECT_LE(m.Number("roll_err_max_rad"), 0.4) << m.text();
  EXPECT_GT(m.Number("distance_m"), 2 * M_PI * 0.75 * 0.9) << "one lap " << m.text();
}

// Flight, ground and back through the supervisor: every hand-over to an allocator ramps (no
// thrust step above 2 N between consecutive board commands), and the robot takes off again from
// lying after rolling 2 m.
TEST(AirGroundScenario, FliesLandsStandsRollsLiesDownAndFliesAgain) {
  const std::string out = TempPath("air_ground");
  auto [rc, log] = RunCli({"scenario", "run", "air_ground", "--out", out}, 200s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("completed")) << m.text();
  for (const char* mode : {"GM_STANDING", "GM_ROLLING", "GM_DOWN", "FS_HOVER"})
    EXPECT_NE(m.text().find(mode), std::string::npos) << mode;
  EXPECT_NE(m.text().find("ALLOC_GROUND -> ALLOC_FLIGHT"), std::string::npos)
      << "the take-off from lying is a hand-over\n"
      << m.text();
  EXPECT_LT(m.Number("max_thrust_jump_max_N"), 2.0) << m.text();
  EXPECT_GE(m.Number("rolled_m"), 2.0) << m.text();
  // It idles in flight: what is left are take-off ticks before it sees the first flight setpoint
  // (thousands while it solved in the air).
  EXPECT_LT(m.Number("ground_solves_in_flight"), 20) << m.text();
}

// Standing vertically, pushed about the CoG frame's roll and pitch axes: back on the vertical.
TEST(DisturbanceScenario, RecoversFromPushesAboutRollAndPitch) {
  const std::string out = TempPath("disturbance");
  auto [rc, log] = RunCli({"scenario", "run", "disturbance", "--out", out}, 150s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("recovered")) << m.text();
  EXPECT_GT(m.Number("max_roll_err_rad"), 0.02) << "the roll push reached the robot\n" << m.text();
  EXPECT_GT(m.Number("max_pitch_err_rad"), 0.02) << "the pitch push reached the robot\n" << m.text();
  EXPECT_LT(m.Number("max_roll_err_rad"), 0.3) << m.text();
  EXPECT_LT(m.Number("max_pitch_err_rad"), 0.3) << m.text();
  EXPECT_GT(m.Number("mean_power_W"), m.Number("mean_power_rest_W")) << "pushed, it works harder\n" << m.text();
}

// Whole-body IK on the ground in the twin: standing on an end link in MANIPULATION, the end
// effector moved 10 cm forward and 10 cm up at 5 cm/s and held there.
TEST(EeReachScenario, TheEndEffectorReachesItsTargetAndTheRobotStaysStanding) {
  const std::string out = TempPath("ee_reach");
  auto [rc, log] = RunCli({"scenario", "run", "ee-reach", "--container", "--out", out}, 150s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("completed")) << m.text();
  EXPECT_TRUE(m.Flag("stayed_standing")) << m.text();
  EXPECT_TRUE(m.Flag("lying_at_end")) << m.text();
  EXPECT_LT(m.Number("ee_err_rms_m"), 0.02) << m.text();
  EXPECT_NEAR(m.Number("time_to_complete_s"), 0.1414 / 0.05, 1.0) << "at the configured 5 cm/s" << m.text();
}

// The paper's button push in the twin (config/scenes/button_push.yaml: 50 mm at 0.78 m): the
// scripted operator turns the robot onto the button, reaches 4 cm in front of it and presses it
// in past its 3 mm press point; the robot stays standing, its pitch calm, the friction inside
// the cone. The prop's travel and force come from the simulator over delta/sim/props.
TEST(ButtonPushScenario, TheButtonIsPressedWhileTheRobotStaysStanding) {
  const std::string out = TempPath("button_push");
  auto [rc, log] = RunCli({"scenario", "run", "button-push", "--container", "--seed", "3", "--out", out}, 200s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("completed")) << m.text();
  EXPECT_TRUE(m.Flag("pressed")) << m.text();
  EXPECT_GE(m.Number("max_travel_m"), 0.003) << m.text();
  EXPECT_LE(m.Number("max_travel_m"), 0.007) << "the button's stop" << m.text();
  EXPECT_LT(m.Number("press_offset_m"), 0.025) << "within the button's radius" << m.text();
  EXPECT_GT(m.Number("max_contact_force_N"), 1.0) << "the robot pushed it\n" << m.text();
  EXPECT_LT(m.Number("max_pitch_osc_rad"), 10.0 * M_PI / 180) << m.text();
  EXPECT_TRUE(m.Flag("stayed_standing")) << m.text();
  EXPECT_TRUE(m.Flag("friction_in_cone")) << m.text();
  EXPECT_TRUE(m.Flag("lying_at_end")) << "back in LOCOMOTION, the standard joints, down\n" << m.text();
}

// Seed 18: after the press, the entry point Leave goes back to lies 1 mm outside the workspace
// (the wheel rolled under the reach), and the IK refuses it as out of reach; the operator re-aims
// a centimetre closer to the end effector and the robot leaves and lies down (it failed there
// before the re-aim).
TEST(ButtonPushScenario, TheWayBackIsReAimedWhenTheEntryPointIsOutOfReach) {
  const std::string out = TempPath("button_push_18");
  auto [rc, log] = RunCli({"scenario", "run", "button-push", "--container", "--seed", "18", "--out", out}, 200s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("completed")) << m.text();
  EXPECT_GE(m.Number("leave_reaims"), 1.0) << "seed 18's entry point was out of reach\n" << m.text();
  EXPECT_TRUE(m.Flag("lying_at_end")) << m.text();
}

// The paper's door in the twin (config/scenes/door_open.yaml: 7 N of friction over a 0.5 m
// slide): the scripted operator puts the end link beside the handle and turns the robot with the
// yaw stick; the door reaches its stop, the robot stays standing (also for 4 s after) and the
// friction inside the cone. Seed 2 (the demo runs seed 1); over seeds 1-72 this passes on 66
// (README).
TEST(DoorOpenScenario, TheDoorSlidesOpenWhileTheRobotStaysStanding) {
  const std::string out = TempPath("door_open");
  auto [rc, log] = RunCli({"scenario", "run", "door-open", "--container", "--seed", "2", "--out", out}, 200s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("completed")) << m.text();
  EXPECT_TRUE(m.Flag("door_open")) << m.text();
  EXPECT_GE(m.Number("door_travel_m"), 0.49) << m.text();
  EXPECT_GT(m.Number("max_contact_force_N"), 7.0) << "the robot pushed past the door's friction\n" << m.text();
  // The push is the whole robot's yaw (the paper's figure: about 5 rad/s^2 commanded about z).
  EXPECT_GT(m.Number("push_yaw_alpha_p50_radps2"), 1.0) << m.text();
  EXPECT_GE(m.Number("push_yaw_alpha_max_radps2"), m.Number("push_yaw_alpha_p50_radps2")) << m.text();
  EXPECT_TRUE(m.Flag("push_plotted")) << "door_push.png (the paper's door panels)\n" << m.text();
  // The paper's estimate of the handle's force from the thrusts follows the twin's contact force
  // (seed 2: 0.42 N RMS over a push that ramps to 9 N).
  EXPECT_GT(m.Number("push_force_est_p50_N"), 1.0) << m.text();
  EXPECT_LT(m.Number("push_force_est_err_rms_N"), 1.5) << m.text();
  EXPECT_TRUE(m.Flag("stayed_standing")) << m.text();
  EXPECT_GT(m.Number("min_plane_tilt_rad"), M_PI / 2 - 0.2) << m.text();
  EXPECT_TRUE(m.Flag("friction_in_cone")) << m.text();
}

// Lockstep: the same seed gives the same door run, metric for metric and sample for sample (the
// push's log too), with the stack in its own processes and inside the simulator's.
TEST(DoorOpenScenario, SameSeedGivesIdenticalMetricsAndPushInEitherDeployment) {
  std::string out[2];
  ASSERT_NO_FATAL_FAILURE(RunInBothDeployments("door-open", 2, 300s, out));
  ExpectIdenticalRuns(ReadSeededRun(out[0], "door_open.csv"), ReadSeededRun(out[1], "door_open.csv"), 2,
                      "the recorder's samples");
  ExpectIdenticalRuns(ReadSeededRun(out[0], "door_push.csv"), ReadSeededRun(out[1], "door_push.csv"), 2,
                      "the push's logs");
}

// Seed 80: the door reaches its stop, and then, in the 4 s the run watches after it, the end link
// slides off the handle at the stop, the robot spins after it and falls over, and the supervisor's
// fall failsafe stops the motors (before the ground allocation eased the torque it cannot meet,
// its failures stopped them first; eased, a fallen robot kept its motors running until the fall
// rule). The run must fail and say so. A failing seed by design: should the push come to hold
// there, this test wants another seed whose watch ends in a failsafe.
TEST(DoorOpenScenario, AFailsafeAfterTheDoorOpensFailsTheRunAndNamesIt) {
  const std::string out = TempPath("door_open_80");
  auto [rc, log] = RunCli({"scenario", "run", "door-open", "--container", "--seed", "80", "--out", out}, 200s);
  EXPECT_NE(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("door_open")) << m.text();
  EXPECT_FALSE(m.Flag("completed")) << m.text();
  EXPECT_THAT(m.Text("failure"), HasSubstr("disarmed while manipulating, at ")) << m.text();
  EXPECT_THAT(m.Text("failure"), HasSubstr("FS_ARM_OFF, MM_MANIPULATION")) << m.text();
  EXPECT_THAT(m.Text("failure"), HasSubstr("failsafe: fell over (link plane ")) << m.text();
}

// A recorded PS4 stream (tests/data/joystick/ps4_kernel_reach.txt, hid-playstation layout)
// drives the stack in the twin from lying to standing to an end-effector move through the teleop
// client's decoding and mapping: OPTIONS arms, L1 + d-pad up stands, L1 + the left stick rolls
// onto an end link, R2 switches to manipulation, R1 + the sticks move the end effector 10 cm
// forward and 10 cm up (2 s each at the IK/teleop's 5 cm/s).
TEST(JoystickReachScenario, ARecordedStreamStandsTheRobotAndMovesTheEndEffector) {
  const std::string out = TempPath("joystick_reach");
  auto [rc, log] = RunCli({"scenario", "run", "joystick-reach", "--container", "--out", out}, 200s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("completed")) << m.text();
  EXPECT_EQ(m.Number("requests_refused"), 0.0) << m.text();
  EXPECT_NE(m.text().find("manipulation@"), std::string::npos) << "R2 became a manipulation request\n" << m.text();
  EXPECT_EQ(m.Text("layout"), "ps4_kernel") << "chosen by the stream's 8 axes and 13 buttons";
  EXPECT_NEAR(m.Number("ee_forward_m"), 0.10, 0.03) << m.text();
  EXPECT_NEAR(m.Number("ee_up_m"), 0.10, 0.03) << m.text();
  EXPECT_TRUE(m.Flag("stayed_standing")) << m.text();
}

// The paper's button pushed through a recorded PS4 stream (tests/data/joystick/ps4_kernel_button.txt):
// arm, stand, roll towards the wall, manipulation, the end effector up and forward, pressed,
// back to where the reach began, locomotion; open loop through the client's mapping.
TEST(JoystickButtonScenario, ARecordedStreamPressesTheButton) {
  const std::string out = TempPath("joystick_button");
  auto [rc, log] = RunCli({"scenario", "run", "joystick-button", "--container", "--out", out}, 200s);
  ASSERT_EQ(rc, 0) << log;
  const MetricsFile m(out + "/metrics.json");
  EXPECT_TRUE(m.Flag("completed")) << m.text();
  EXPECT_EQ(m.Number("requests_refused"), 0.0) << m.text();
  EXPECT_TRUE(m.Flag("pressed")) << m.text();
  EXPECT_GE(m.Number("max_travel_m"), 0.003) << m.text();
  EXPECT_TRUE(m.Flag("stayed_standing")) << m.text();
  EXPECT_TRUE(m.Flag("friction_in_cone")) << m.text();
}

// The paper's door through a recorded PS4 stream (tests/data/joystick/ps4_kernel_door.txt): the
// same approach, the robot turned left and the end effector forward past the handle, then the
// right stick turns the whole robot against the handle until the door slides to its stop, and the
// robot stays standing after it (the ground allocator bleeds the yaw integral off the spin that
// follows the breakaway; before that rule the robot was lost there on every seed). Known limit
// (README): on 6 of seeds 1-12 the open-loop push stops the door 2-6 cm short of its stop.
TEST(JoystickDoorScenario, ARecordedStreamOpensTheDoor) {
  const std::string out = TempPath("joystick_door");
  auto [rc, log] = RunCli({"scenario", "run", "joystick-door", "--container", "--out", out}, 200s);
  const MetricsFile m(out + "/metrics.json");
  EXPECT_EQ(m.Number("requests_refused"), 0.0) << m.text();
  EXPECT_TRUE(m.Flag("door_open")) << m.text() << log;
  EXPECT_GE(m.Number("door_travel_m"), 0.5) << m.text();
  EXPECT_TRUE(m.Flag("stayed_standing")) << m.text();
  // The push logged as door_open logs it: the whole robot's yaw pushed the handle.
  EXPECT_TRUE(m.Flag("push_plotted")) << m.text();
  EXPECT_GT(m.Number("push_yaw_alpha_p50_radps2"), 1.0) << m.text();
  EXPECT_GT(m.Number("push_force_est_p50_N"), 1.0) << m.text();
  EXPECT_EQ(rc, 0) << log;
}

}  // namespace
}  // namespace delta::testing
