// The supervisor's core on a manual clock (10 ms ticks, as the component runs it) against a
// board-link double: what reaches the board, and when, to the tick.
#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "supervisor_rig.hpp"

namespace delta::supervision {
namespace {

TEST(SupervisorTest, WithoutBoardStatusTheFirstCommandIsDisarmedAfterExactlyOneSecond) {
  SupervisorRig rig;
  rig.bridge_on = false;
  EXPECT_EQ(rig.TickUntil([](const SupervisorOutput& o) { return o.board.has_value(); }), 101)
      << "ticks at 0 .. 990 ms hold the board command; the tick at 1000 ms sends it";
  EXPECT_EQ(rig.board.commands, 1);
  EXPECT_FALSE(rig.board.armed);
}

TEST(SupervisorTest, WithBoardStatusTheFirstTickCommands) {
  SupervisorRig rig;
  const SupervisorOutput out = rig.Tick();
  ASSERT_TRUE(out.board.has_value());
  EXPECT_FALSE(out.board->armed);
  EXPECT_EQ(out.board->allocator, delta_msg_ALLOC_SUPERVISOR_SAFE);
  EXPECT_EQ(out.mode.flight_state, delta_msg_FS_ARM_OFF);
}

TEST(SupervisorTest, ArmIsRefusedUntilTheBoardHasAcknowledgedDisarmedThenArmsAfterTheBoardInfoDelay) {
  SupervisorRig rig;
  rig.board.known = false;  // a bridge that has just (re)started
  SupervisorOutput out = rig.Request(delta_msg_CMD_ARM);
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("board"));
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("board not confirmed disarmed (BOARD_UNKNOWN)"));
  // The disarmed command of that tick is acknowledged; the next status (at 100 ms) says so.
  while (rig.now_ns <= 100 * kMs) rig.Tick();
  out = rig.Request(delta_msg_CMD_ARM);
  EXPECT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  EXPECT_EQ(out.mode.flight_state, delta_msg_FS_START);
  ASSERT_TRUE(out.board.has_value());
  EXPECT_FALSE(out.board->armed) << "START: the board gets its info before the motors arm";
  const int ticks = rig.TickUntil([](const SupervisorOutput& o) { return o.board && o.board->armed; });
  EXPECT_EQ(ticks, 30) << "arm_delay_s = 0.3 s at 10 ms";
  EXPECT_TRUE(rig.board.armed);
}

TEST(SupervisorTest, ABoardFoundArmedInTheAirIsForceLandedAndDisarmedAfterHalfASecondAtRest) {
  SupervisorRig rig;
  rig.board.armed = true;  // a predecessor died in flight
  SupervisorOutput out = rig.Tick();
  EXPECT_EQ(out.mode.flight_state, delta_msg_FS_FORCE_LANDING);
  EXPECT_FALSE(out.board.has_value()) << "force landing: the stream stops, the bridge and the board land";
  ASSERT_FALSE(out.log.empty());
  EXPECT_THAT(out.log.front().text, HasSubstr("board found armed at supervisor start-up"));
  // The IMU reads rest throughout: the rest check decides alone (land_check_duration_s).
  const int ticks =
      rig.TickUntil([](const SupervisorOutput& o) { return o.mode.flight_state == delta_msg_FS_ARM_OFF; });
  EXPECT_EQ(ticks, 50) << "at rest from the adoption at 0 ms: ARM_OFF in the tick at 500 ms";
  out = rig.Tick();
  ASSERT_TRUE(out.board.has_value());
  EXPECT_FALSE(out.board->armed);
  EXPECT_FALSE(rig.board.armed);
}

TEST(SupervisorTest, ABoardFoundArmedOnTheFramesStopsTheMotorsAtOnce) {
  SupervisorRig rig;
  rig.board.armed = true;
  rig.StandOnFrames();
  const SupervisorOutput out = rig.Tick();
  EXPECT_EQ(out.mode.flight_state, delta_msg_FS_ARM_OFF);
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("on its frames: motors stopped"));
  ASSERT_TRUE(out.board.has_value());
  EXPECT_FALSE(out.board->armed);
  EXPECT_FALSE(rig.board.armed);
}

// Armed on the floor (ARM_ON), then the state machine's failsafes.
TEST(SupervisorTest, AStaleRobotStateOnTheGroundStopsTheMotorsOnTheFirstTickPastItsMaximumAge) {
  ArmedRig rig;
  ASSERT_EQ(rig.sup().flight_state(), delta_msg_FS_ARM_ON);
  rig.StandOnFrames();
  SupervisorOutput out = rig.Request(delta_msg_CMD_STAND);
  ASSERT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  EXPECT_EQ(out.mode.ground_mode, delta_msg_GM_STANDING);
  rig.estimator_on = false;  // the last state was the one of the STAND tick
  const int ticks =
      rig.TickUntil([](const SupervisorOutput& o) { return o.mode.flight_state == delta_msg_FS_ARM_OFF; });
  EXPECT_EQ(ticks, 51) << "max age 500 ms: 510 ms after the last state is the first tick with it stale";
  out = rig.Tick();
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("estimator unhealthy (robot state stale)"));
  ASSERT_TRUE(out.board.has_value());
  EXPECT_FALSE(out.board->armed);
}

TEST(SupervisorTest, AStaleGroundAllocatorWhileStandingStopsTheMotorsWithTheReason) {
  ArmedRig rig;
  rig.StandOnFrames();
  rig.Request(delta_msg_CMD_STAND);
  rig.allocators_on = false;
  const int ticks =
      rig.TickUntil([](const SupervisorOutput& o) { return o.mode.flight_state == delta_msg_FS_ARM_OFF; });
  EXPECT_EQ(ticks, 11) << "max age 100 ms: 110 ms after the STAND tick's command is the first tick with it stale";
  const SupervisorOutput out = rig.Tick();
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("ground allocator command stale, motors stopped"));
  EXPECT_FALSE(rig.board.armed);
}

// Stood up, the link plane 0.9 rad from vertical (fallen_rad 0.8): the robot fell over, whatever
// its allocator still manages; the motors stop on the first tick with the reason.
TEST(SupervisorTest, AStandingRobotThatFallsOverStopsTheMotorsWithTheReason) {
  StandingRig rig(1);
  ASSERT_EQ(rig.Tick().mode.ground_mode, delta_msg_GM_STANDING);
  const Eigen::Quaterniond leaning(Eigen::AngleAxisd(M_PI / 2 - 0.5, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond fallen(Eigen::AngleAxisd(M_PI / 2 - 0.9, Eigen::Vector3d::UnitX()));
  auto set = [&](const Eigen::Quaterniond& q) {
    const double v[4] = {q.w(), q.x(), q.y(), q.z()};
    for (int k = 0; k < 4; ++k) rig.robot().q_WB[k] = rig.robot().q_WC[k] = v[k];
  };
  set(leaning);
  EXPECT_EQ(rig.Tick().mode.flight_state, delta_msg_FS_ARM_ON) << "0.5 rad of lean is not a fall";
  set(fallen);
  const SupervisorOutput out = rig.Tick();
  EXPECT_EQ(out.mode.flight_state, delta_msg_FS_ARM_OFF);
  EXPECT_THAT(out.mode.last_transition_reason,
              HasSubstr("failsafe: fell over (link plane 0.90 rad from vertical, limit 0.80), motors stopped"));
  rig.Tick();
  EXPECT_FALSE(rig.board.armed);
}

// The ground allocator idles in flight and may have died: standing is refused with the reason
// instead of being accepted and stopped by the stale-command failsafe on its first tick.
TEST(SupervisorTest, StandIsRefusedWithoutACurrentGroundCommandAndTheMotorsStayArmed) {
  ArmedRig rig;
  rig.StandOnFrames();
  rig.ground_allocator_on = false;
  for (int k = 0; k < 11; ++k) rig.Tick();  // past the ground command's maximum age (100 ms)
  SupervisorOutput out = rig.Request(delta_msg_CMD_STAND);
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("stand: the ground allocator has no current command"));
  EXPECT_EQ(out.mode.ground_mode, delta_msg_GM_FLYING);
  EXPECT_EQ(out.mode.flight_state, delta_msg_FS_ARM_ON);
  EXPECT_TRUE(rig.board.armed);
  rig.ground_allocator_on = true;
  rig.Tick();
  out = rig.Request(delta_msg_CMD_STAND);
  EXPECT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  EXPECT_EQ(out.mode.ground_mode, delta_msg_GM_STANDING);
}

TEST(SupervisorTest, TheSameFramesGiveTheSameDecisions) {
  auto run = [] {
    ArmedRig rig;
    rig.StandOnFrames();
    rig.Request(delta_msg_CMD_STAND);
    std::vector<double> thrusts;
    for (int k = 0; k < 200; ++k) {
      const auto out = rig.Tick();
      thrusts.push_back(out.board ? out.board->thrust_N[0] : -1.0);
    }
    return thrusts;
  };
  EXPECT_EQ(run(), run());
}

TEST(SupervisorTest, AStalledTickIsInTheLog) {
  SupervisorRig rig;
  rig.Tick();
  rig.now_ns += 300 * kMs;  // the supervisor did not run for 0.31 s
  const SupervisorOutput out = rig.Tick();
  bool said = false;
  for (const auto& l : out.log)
    said = said || l.text.rfind("flight state machine: 0.310 s since the previous update", 0) == 0;
  EXPECT_TRUE(said);
}

// Standing on the frames after the stand-up, the contact on `link` (0-based).
TEST(SupervisorManipulationTest, TheMotionFlagNeedsAnEndLinkOnTheGroundOrHovering) {
  ArmedRig lying;
  SupervisorOutput out = lying.Request(delta_msg_CMD_MANIPULATION);
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("manipulation: stand on the ground or hover first"));
  StandingRig on_baselink(1);
  out = on_baselink.Request(delta_msg_CMD_MANIPULATION);
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("stand on link 1 or link 3 (the contact is on link 2)"));
  StandingRig on_link1(0);
  out = on_link1.Request(delta_msg_CMD_MANIPULATION);
  EXPECT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  EXPECT_EQ(out.mode.motion_mode, delta_msg_MM_MANIPULATION);
}

TEST(SupervisorManipulationTest, SetpointsAreFollowedOnlyInManipulationAndRefusalsSayWhy) {
  StandingRig rig(0);
  rig.SendManipulation(rig.Ground(0.0, 1.5, 1.8));
  SupervisorOutput out = rig.Tick();
  EXPECT_STREQ(out.mode.manipulation_status, "manipulation setpoint refused: not in MANIPULATION");
  ASSERT_TRUE(out.board.has_value());
  EXPECT_FALSE(out.board->joint_targets_valid) << "the joints stay where they are";
  rig.Request(delta_msg_CMD_MANIPULATION);
  rig.SendManipulation(rig.Ground(0.005, 1.5, 1.8));
  out = rig.Tick();
  EXPECT_STREQ(out.mode.manipulation_status, "following the whole-body IK");
  ASSERT_TRUE(out.board && out.board->joint_targets_valid);
  EXPECT_DOUBLE_EQ(out.board->joint_target_rad[0], 1.5);
  EXPECT_DOUBLE_EQ(out.board->joint_target_rad[1], 1.8);
  ASSERT_TRUE(out.setpoint && out.setpoint->baselink_rpy_valid);
  EXPECT_DOUBLE_EQ(out.setpoint->rpy_WB_rad[1], 0.005);
  EXPECT_DOUBLE_EQ(out.setpoint->rpy_WB_rad[0], M_PI / 2);
  // A jump of the baselink beyond the rolling rate limit (1 rad/s) is refused, not smoothed.
  rig.SendManipulation(rig.Ground(0.5, 1.5, 1.8));
  out = rig.Tick();
  EXPECT_THAT(out.mode.manipulation_status, HasSubstr("exceeds the rolling rate limits"));
  EXPECT_DOUBLE_EQ(out.setpoint->rpy_WB_rad[1], 0.005) << "the last reference holds";
  // Joints outside the description's limits.
  rig.SendManipulation(rig.Ground(0.005, 1.5, 2.5));
  out = rig.Tick();
  EXPECT_THAT(out.mode.manipulation_status, HasSubstr("q2 = 2.5 rad outside the joint limits"));
  EXPECT_DOUBLE_EQ(out.board->joint_target_rad[1], 1.8);
  // Back to locomotion: the IK no longer moves the robot, and roll is allowed again.
  out = rig.Request(delta_msg_CMD_LOCOMOTION);
  EXPECT_TRUE(out.mode.last_request_accepted) << out.mode.last_request_error;
  rig.SendManipulation(rig.Ground(0.006, 1.5, 1.8));
  out = rig.Tick();
  EXPECT_STREQ(out.mode.manipulation_status, "manipulation setpoint refused: not in MANIPULATION");
}

TEST(SupervisorManipulationTest, JointCommandsAndRollAreRefusedWhileTheIkHasTheJoints) {
  StandingRig rig(2);
  ASSERT_TRUE(rig.Request(delta_msg_CMD_MANIPULATION).mode.last_request_accepted);
  msg::ModeCommand joints{};
  joints.kind = delta_msg_CMD_JOINTS;
  joints.arg_count = 2;
  joints.args[0] = joints.args[1] = 1.0;
  SupervisorOutput out = rig.Tick({joints});
  EXPECT_FALSE(out.mode.last_request_accepted);
  EXPECT_THAT(out.mode.last_request_error, HasSubstr("in MANIPULATION the whole-body IK sets the joints"));
  out = rig.Request(delta_msg_CMD_ROLL);
  EXPECT_FALSE(out.mode.last_request_accepted);
}

bool Logged(const SupervisorOutput& out, const std::string& text) {
  for (const auto& l : out.log)
    if (l.text.find(text) != std::string::npos) return true;
  return false;
}

// Standing, the pad's dead-man held: the forward stick rolls at teleop.roll_pitch_rate (0.5
// rad/s at full stick), the yaw stick steers (0.3 rad/s); centred sticks leave it standing; the
// dead-man let go stops the roll, and so does a teleop stream that falls silent for 0.5 s.
TEST(SupervisorTeleopTest, TheSticksRollAStandingRobotAndLettingGoOrSilenceStopsIt) {
  StandingRig rig(1);
  rig.SendTeleop(true, 0.0, 0.0);
  SupervisorOutput out = rig.Tick();
  EXPECT_EQ(out.mode.ground_mode, delta_msg_GM_STANDING) << "centred sticks do not start a roll";
  rig.SendTeleop(true, 1.0, -0.5);
  out = rig.Tick();
  EXPECT_EQ(out.mode.ground_mode, delta_msg_GM_ROLLING);
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("rolling at 0.5 rad/s pitch, -0.15 rad/s yaw"));
  rig.SendTeleop(false, 1.0, 0.0);
  out = rig.Tick();
  EXPECT_TRUE(Logged(out, "dead-man released, rolling stopped"));
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("rolling at 0 rad/s pitch, 0 rad/s yaw"));
  rig.SendTeleop(true, 0.4, 0.0);
  out = rig.Tick();
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("rolling at 0.2 rad/s pitch"));
  int silent_ticks = 0;
  while (!Logged(out, "failsafe: teleop silent") && silent_ticks < 200) out = rig.Tick(), ++silent_ticks;
  EXPECT_EQ(silent_ticks, 51) << "the first tick past 0.5 s without a sample";
  EXPECT_THAT(out.mode.last_transition_reason, HasSubstr("rolling at 0 rad/s pitch"));
  EXPECT_EQ(out.mode.ground_mode, delta_msg_GM_ROLLING) << "stopped where it is, still on its frames";
}

// Lying, or not yet armed, the sticks roll nothing and say so once.
TEST(SupervisorTeleopTest, TheSticksRollNothingBeforeTheRobotStands) {
  SupervisorRig rig;
  rig.SendTeleop(true, 1.0, 0.0);
  SupervisorOutput out = rig.Tick();
  EXPECT_EQ(out.mode.ground_mode, delta_msg_GM_FLYING) << "lying: no ground mode";
  EXPECT_TRUE(Logged(out, "teleop:")) << "the refusal is in the log";
  rig.SendTeleop(true, 1.0, 0.0);
  out = rig.Tick();
  EXPECT_FALSE(Logged(out, "teleop:")) << "said once, not at the stream's rate";
}

}  // namespace
}  // namespace delta::supervision
