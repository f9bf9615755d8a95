#include "delta/supervision/flight_state_machine.hpp"

#include <gtest/gtest.h>

namespace delta::supervision {
namespace {

SupervisorInputs Healthy(double z = 0.0) {
  SupervisorInputs in;
  in.estimator_healthy = true;
  in.allocator_alive = true;
  in.p_W = Eigen::Vector3d(0, 0, z);
  return in;
}

// The robot follows the reference exactly (a perfect controller), resting on the floor at z = 0.
SupervisorInputs Tracking(const FlightStateMachine& sm, double thrust_N = 36.0) {
  SupervisorInputs in = Healthy(std::max(0.0, sm.target().p.z()));
  in.v_W = sm.target().p.z() > 0.0 ? sm.target().v : Eigen::Vector3d::Zero();
  in.imu_at_rest = true;
  in.thrust_N = thrust_N;
  return in;
}

TEST(FlightStateMachineTest, ArmTakeoffHoverLandSequence) {
  FlightStateMachine sm;
  std::string err;
  ASSERT_TRUE(sm.Update(core::Time::AtSeconds(0.0), Healthy(), Request::kArm, &err)) << err;
  EXPECT_EQ(sm.state(), delta_msg_FS_START);
  sm.Update(core::Time::AtSeconds(0.5), Healthy(), Request::kNone, nullptr);
  EXPECT_EQ(sm.state(), delta_msg_FS_ARM_ON);
  ASSERT_TRUE(sm.Update(core::Time::AtSeconds(0.6), Healthy(), Request::kTakeoff, &err));
  EXPECT_EQ(sm.state(), delta_msg_FS_TAKEOFF);
  EXPECT_DOUBLE_EQ(sm.target().p.z(), 0.0) << "the climb starts where the robot is";
  EXPECT_TRUE(sm.hold_integrators()) << "on the floor";
  // Minimum-jerk climb: 1.875 h / v_peak = 7.5 s for 0.8 m at 0.2 m/s, never above 0.8 m.
  double t = 0.6, peak_v = 0.0, max_z = 0.0;
  for (; t < 15.0 && sm.state() == delta_msg_FS_TAKEOFF; t += 0.01) {
    sm.Update(core::Time::AtSeconds(t), Tracking(sm), Request::kNone, nullptr);
    peak_v = std::max(peak_v, sm.target().v.z());
    max_z = std::max(max_z, sm.target().p.z());
    if (sm.target().p.z() > 0.03) {
      EXPECT_FALSE(sm.hold_integrators()) << "airborne: integrators run";
    }
  }
  EXPECT_EQ(sm.state(), delta_msg_FS_HOVER);
  EXPECT_EQ(sm.reason(), "takeoff height reached");
  EXPECT_NEAR(t - 0.6, 7.5 + 1.0, 0.05) << "climb, then 1 s converged";
  EXPECT_NEAR(peak_v, 0.2, 1e-3);
  EXPECT_LE(max_z, 0.8 + 1e-12);
  ASSERT_TRUE(sm.Update(core::Time::AtSeconds(t), Tracking(sm), Request::kLand, &err));
  EXPECT_EQ(sm.state(), delta_msg_FS_LAND);
  // Down at 0.3 m/s; on the floor the thrust falls to 80 % of hover.
  const double land_t = t;
  for (; t < land_t + 10.0 && sm.state() == delta_msg_FS_LAND; t += 0.01) {
    sm.Update(core::Time::AtSeconds(t), Tracking(sm, sm.target().p.z() > 0.0 ? 36.0 : 29.0), Request::kNone, nullptr);
    EXPECT_GE(sm.target().p.z(), -0.15 - 1e-9) << "the reference never runs away below the floor";
  }
  EXPECT_EQ(sm.state(), delta_msg_FS_STOP);
  EXPECT_NEAR(t - land_t, 0.8 / 0.3 + 0.3, 0.1);
  EXPECT_EQ(sm.reason(),
            "touchdown: 0.000 m above the floor, 0.000 m/s, IMU at rest, thrust at 81 % of hover; thrust to idle");
  EXPECT_TRUE(sm.hold_integrators());
  EXPECT_TRUE(sm.motors_armed());
  sm.Update(core::Time::AtSeconds(t + 0.5), Tracking(sm, 29.0), Request::kNone, nullptr);
  EXPECT_NEAR(sm.thrust_scale(), 0.5, 0.02) << "ramping to idle over 1 s";
  sm.Update(core::Time::AtSeconds(t + 1.01), Tracking(sm, 29.0), Request::kNone, nullptr);
  EXPECT_EQ(sm.state(), delta_msg_FS_ARM_OFF);
  EXPECT_EQ(sm.reason(), "landed: motors stopped");
}

TEST(FlightStateMachineTest, ALandingOnSomethingEndsInArmOffWithTheReason) {
  FlightStateMachine sm;
  sm.Update(core::Time::AtSeconds(0.0), Healthy(), Request::kArm, nullptr);
  sm.Update(core::Time::AtSeconds(0.5), Healthy(), Request::kNone, nullptr);
  sm.Update(core::Time::AtSeconds(0.6), Healthy(), Request::kTakeoff, nullptr);
  double t = 0.6;
  for (; t < 15.0 && sm.state() == delta_msg_FS_TAKEOFF; t += 0.01)
    sm.Update(core::Time::AtSeconds(t), Tracking(sm), Request::kNone, nullptr);
  ASSERT_EQ(sm.state(), delta_msg_FS_HOVER);
  sm.Update(core::Time::AtSeconds(t), Tracking(sm), Request::kLand, nullptr);
  // Blocked 0.3 m above the floor (a box under it), at rest.
  auto blocked = Healthy(0.3);
  blocked.imu_at_rest = true;
  blocked.thrust_N = 30.0;
  const double land_t = t;
  for (; t < land_t + 30.0 && sm.state() == delta_msg_FS_LAND; t += 0.01)
    sm.Update(core::Time::AtSeconds(t), blocked, Request::kNone, nullptr);
  EXPECT_EQ(sm.state(), delta_msg_FS_STOP);
  EXPECT_NEAR(t - land_t, 0.8 / 0.3 + 8.0, 0.05) << "the expected descent plus land_timeout_s";
  EXPECT_EQ(sm.reason().rfind("landing blocked: at rest 0.300 m above the take-off floor", 0), 0u) << sm.reason();
  // Not at rest (hovering there, sensors disagreeing): force landing instead.
  FlightStateMachine sm2;
  sm2.Update(core::Time::AtSeconds(0.0), Healthy(), Request::kArm, nullptr);
  sm2.Update(core::Time::AtSeconds(0.5), Healthy(), Request::kNone, nullptr);
  sm2.Update(core::Time::AtSeconds(0.6), Healthy(), Request::kTakeoff, nullptr);
  for (t = 0.6; t < 15.0 && sm2.state() == delta_msg_FS_TAKEOFF; t += 0.01)
    sm2.Update(core::Time::AtSeconds(t), Tracking(sm2), Request::kNone, nullptr);
  sm2.Update(core::Time::AtSeconds(t), Tracking(sm2), Request::kLand, nullptr);
  auto hovering = Healthy(0.3);
  hovering.v_W.z() = 0.2;
  for (const double t0 = t; t < t0 + 30.0 && sm2.state() == delta_msg_FS_LAND; t += 0.01)
    sm2.Update(core::Time::AtSeconds(t), hovering, Request::kNone, nullptr);
  EXPECT_EQ(sm2.state(), delta_msg_FS_FORCE_LANDING);
  EXPECT_EQ(sm2.reason().rfind("landing did not touch down within", 0), 0u) << sm2.reason();
}

TEST(FlightStateMachineTest, ArmIsRefusedNamingTheFailedPreArmCheck) {
  FlightStateMachine sm;
  auto in = Healthy();
  in.prearm_failure = "board: link down";
  std::string err;
  EXPECT_FALSE(sm.Update(core::Time::AtSeconds(0.0), in, Request::kArm, &err));
  EXPECT_EQ(err, "arm: pre-arm check failed: board: link down");
  EXPECT_EQ(sm.state(), delta_msg_FS_ARM_OFF);
}

TEST(FlightStateMachineTest, RefusesOutOfOrderRequestsWithAReason) {
  FlightStateMachine sm;
  std::string err;
  EXPECT_FALSE(sm.Update(core::Time::AtSeconds(0.0), Healthy(), Request::kTakeoff, &err));
  EXPECT_EQ(err, "takeoff: arm first");
  auto sick = Healthy();
  sick.estimator_healthy = false;
  sick.estimator_reason = "mocap timeout";
  EXPECT_FALSE(sm.Update(core::Time::AtSeconds(0.0), sick, Request::kArm, &err));
  EXPECT_EQ(err, "arm: estimator unhealthy (mocap timeout)");
}

// Armed and taking off at t = 0.6 s, as every failsafe case starts.
FlightStateMachine TakingOff() {
  FlightStateMachine sm;
  sm.Update(core::Time::AtSeconds(0.0), Healthy(), Request::kArm, nullptr);
  sm.Update(core::Time::AtSeconds(0.5), Healthy(), Request::kNone, nullptr);
  sm.Update(core::Time::AtSeconds(0.6), Healthy(), Request::kTakeoff, nullptr);
  return sm;
}

struct FailsafeCase {
  const char* name;
  bool healthy, allocator;
  const char* reason;
};

class FailsafeTest : public ::testing::TestWithParam<FailsafeCase> {};

TEST_P(FailsafeTest, FlyingFailuresForceALandingAndSayWhy) {
  FlightStateMachine sm = TakingOff();
  auto in = Healthy(0.3);
  in.estimator_healthy = GetParam().healthy;
  in.estimator_reason = "mocap timeout";
  in.allocator_alive = GetParam().allocator;
  sm.Update(core::Time::AtSeconds(0.7), in, Request::kNone, nullptr);
  EXPECT_EQ(sm.state(), delta_msg_FS_FORCE_LANDING);
  EXPECT_EQ(sm.reason(), GetParam().reason);
}

INSTANTIATE_TEST_SUITE_P(
    All, FailsafeTest,
    ::testing::Values(FailsafeCase{"estimator", false, true, "failsafe: estimator unhealthy (mocap timeout)"},
                      FailsafeCase{"allocator", true, false, "failsafe: flight allocator command stale"}),
    [](const auto& info) { return std::string(info.param.name); });

// Mocap lost: the estimator's velocity is not to be trusted, so only the IMU at rest ends the
// force landing, and only after it has stayed at rest for the land check duration.
TEST(FlightStateMachineTest, ForceLandingWithoutEstimatorHaltsOnlyOnceTheImuIsAtRest) {
  FlightStateMachine sm = TakingOff();
  auto lost = Healthy(0.5);
  lost.estimator_healthy = false;
  lost.estimator_reason = "mocap timeout";
  lost.v_W.z() = 0.0;  // a drifting estimate that happens to look still must not end the landing
  double t = 0.7;
  for (; t < 3.0; t += 0.01) sm.Update(core::Time::AtSeconds(t), lost, Request::kNone, nullptr);
  EXPECT_EQ(sm.state(), delta_msg_FS_FORCE_LANDING) << "falling: IMU not at rest";
  lost.imu_at_rest = true;
  const double rest_from = t;
  for (; t < rest_from + 0.4; t += 0.01) sm.Update(core::Time::AtSeconds(t), lost, Request::kNone, nullptr);
  EXPECT_EQ(sm.state(), delta_msg_FS_FORCE_LANDING) << "at rest for less than land_check_duration";
  for (; t < rest_from + 0.7; t += 0.01) sm.Update(core::Time::AtSeconds(t), lost, Request::kNone, nullptr);
  EXPECT_EQ(sm.state(), delta_msg_FS_ARM_OFF);
  EXPECT_EQ(sm.reason(), "force landing finished: at rest (IMU)");
}

// After an IMU gap the estimator's velocity and position swing on a robot resting on the floor:
// the force landing ends on the IMU at rest, whatever the estimate says; while the IMU reads the
// board's thrust deficit (descending) it does not.
TEST(FlightStateMachineTest, ForceLandingEndsOnTheImuAtRestNotOnTheEstimate) {
  FlightStateMachine sm = TakingOff();
  auto in = Healthy(0.3);
  in.allocator_alive = false;
  in.allocator_reason = "flight allocator command stale";
  double t = 0.7;
  sm.Update(core::Time::AtSeconds(t), in, Request::kNone, nullptr);
  ASSERT_EQ(sm.state(), delta_msg_FS_FORCE_LANDING);
  in.imu_at_rest = false;  // descending on the ramp: the IMU reads the deficit
  for (; t < 3.0; t += 0.01) {
    in.v_W.z() = 0.0;  // an estimate that happens to look still must not end it
    sm.Update(core::Time::AtSeconds(t), in, Request::kNone, nullptr);
  }
  EXPECT_EQ(sm.state(), delta_msg_FS_FORCE_LANDING);
  in.imu_at_rest = true;
  const double rest_from = t;
  for (; t < rest_from + 0.7; t += 0.01) {
    in.v_W.z() = 0.7 * std::sin(3.0 * t);   // the velocity state swinging
    in.p_W.z() = 0.05 * std::sin(2.0 * t);  // and the position drifting
    sm.Update(core::Time::AtSeconds(t), in, Request::kNone, nullptr);
  }
  EXPECT_EQ(sm.state(), delta_msg_FS_ARM_OFF);
  EXPECT_EQ(sm.reason(), "force landing finished: at rest");
}

// A supervisor restarted over an armed board: in the air it force-lands (the board is already
// descending) and disarms on the rest check alone; on its frames it stops the motors at once.
TEST(FlightStateMachineTest, AnArmedBoardFoundAtStartUpIsForceLandedInTheAirAndStoppedOnItsFrames) {
  FlightStateMachine air;
  ASSERT_TRUE(air.AdoptArmedBoard(core::Time::AtSeconds(5.0), delta_msg_BOARD_FORCE_LANDING, false));
  EXPECT_EQ(air.state(), delta_msg_FS_FORCE_LANDING);
  EXPECT_TRUE(air.motors_armed()) << "no disarm command while it may be in the air";
  auto in = Healthy(0.05);
  in.imu_at_rest = true;
  double t = 5.0;
  for (; t < 5.45; t += 0.01) air.Update(core::Time::AtSeconds(t), in, Request::kNone, nullptr);
  EXPECT_EQ(air.state(), delta_msg_FS_FORCE_LANDING) << "at rest for less than 0.5 s";
  for (; t < 5.6; t += 0.01) air.Update(core::Time::AtSeconds(t), in, Request::kNone, nullptr);
  EXPECT_EQ(air.state(), delta_msg_FS_ARM_OFF) << "adopted: no 1 s minimum in FORCE_LANDING";
  FlightStateMachine frames;
  ASSERT_TRUE(frames.AdoptArmedBoard(core::Time::AtSeconds(5.0), delta_msg_BOARD_ARMED, true));
  EXPECT_EQ(frames.state(), delta_msg_FS_ARM_OFF);
  EXPECT_EQ(frames.reason(), "board found armed at supervisor start-up, the robot on its frames: motors stopped");
  FlightStateMachine disarmed;
  EXPECT_FALSE(disarmed.AdoptArmedBoard(core::Time::AtSeconds(5.0), delta_msg_BOARD_DISARMED, false));
  EXPECT_FALSE(disarmed.AdoptArmedBoard(core::Time::AtSeconds(5.0), delta_msg_BOARD_UNKNOWN, false))
      << "unknown: the bridge's ARM_OFF level decides";
}

// Hovering at 0.8 m from t = 10 s (the climb takes 7.5 s, then 1 s converged).
constexpr double kHoverAt = 10.0;
FlightStateMachine Hovering() {
  FlightStateMachine sm = TakingOff();
  for (double t = 0.7; t < kHoverAt - 0.005; t += 0.01)
    sm.Update(core::Time::AtSeconds(t), Healthy(sm.target().p.z()), Request::kNone, nullptr);
  return sm;
}

TEST(FlightStateMachineTest, GotoMovesTheReferenceAtTheGotoSpeedWithFeedForward) {
  FlightStateMachine sm = Hovering();
  ASSERT_EQ(sm.state(), delta_msg_FS_HOVER);
  std::string err;
  ASSERT_TRUE(sm.Goto(Eigen::Vector3d(1.0, 0.0, 0.8), 0.5, &err)) << err;
  double t = kHoverAt;
  for (int k = 0; k < 100; ++k, t += 0.01) sm.Update(core::Time::AtSeconds(t), Healthy(0.8), Request::kNone, nullptr);
  EXPECT_NEAR(sm.target().p.x(), 0.5, 1e-9) << "1 s at 0.5 m/s";
  EXPECT_NEAR(sm.target().v.x(), 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(sm.target().yaw, 0.5);
  for (int k = 0; k < 200; ++k, t += 0.01) sm.Update(core::Time::AtSeconds(t), Healthy(0.8), Request::kNone, nullptr);
  EXPECT_DOUBLE_EQ(sm.target().p.x(), 1.0);
  EXPECT_DOUBLE_EQ(sm.target().v.norm(), 0.0) << "arrived: no feed-forward left";
}

TEST(FlightStateMachineTest, GotoAndTrajectoryAreRefusedUnlessHovering) {
  FlightStateMachine sm = TakingOff();
  std::string err;
  EXPECT_FALSE(sm.Goto(Eigen::Vector3d(1, 0, 1), std::nullopt, &err));
  EXPECT_EQ(err, "goto: only while hovering");
  EXPECT_FALSE(sm.Track(core::Time::AtSeconds(0.7), Setpoint{}, &err));
  EXPECT_EQ(err, "trajectory: only while hovering");
  FlightStateMachine h = Hovering();
  EXPECT_FALSE(h.Goto(Eigen::Vector3d(NAN, 0, 1), std::nullopt, &err));
  EXPECT_EQ(err, "goto: target is not finite");
}

// Outside hover a stick deflection is refused with the reason; centred sticks (the dead-man held
// in a chord while lying) ask for nothing and get no refusal to report.
TEST(FlightStateMachineTest, TeleopOutsideHoverIsRefusedOnlyWhenTheSticksAskForMotion) {
  FlightStateMachine sm = TakingOff();
  std::string err;
  EXPECT_FALSE(sm.Teleop(core::Time::AtSeconds(0.7), Eigen::Vector3d(0.2, 0, 0), 0.0, &err));
  EXPECT_EQ(err, "teleop: only while hovering");
  err.clear();
  EXPECT_FALSE(sm.Teleop(core::Time::AtSeconds(0.7), Eigen::Vector3d::Zero(), 0.0, &err));
  EXPECT_EQ(err, "");
  EXPECT_FALSE(sm.teleop_active());
}

TEST(FlightStateMachineTest, AStoppedTrajectoryIsHeldWithoutFeedForward) {
  FlightStateMachine sm = Hovering();
  Setpoint s;
  s.p = Eigen::Vector3d(0.75, 0.0, 0.8);
  s.v = Eigen::Vector3d(0.0, 0.3, 0.0);
  s.a = Eigen::Vector3d(-0.12, 0.0, 0.0);
  std::string err;
  ASSERT_TRUE(sm.Track(core::Time::AtSeconds(kHoverAt), s, &err)) << err;
  sm.Update(core::Time::AtSeconds(kHoverAt + 0.1), Healthy(0.8), Request::kNone, nullptr);
  EXPECT_DOUBLE_EQ(sm.target().v.y(), 0.3) << "fresh sample: feed-forward kept";
  sm.Update(core::Time::AtSeconds(kHoverAt + 0.3), Healthy(0.8), Request::kNone, nullptr);
  EXPECT_DOUBLE_EQ(sm.target().v.norm(), 0.0);
  EXPECT_DOUBLE_EQ(sm.target().a.norm(), 0.0);
  EXPECT_DOUBLE_EQ(sm.target().p.x(), 0.75) << "held where the stream stopped";
}

// A streamed turn's yaw rate and acceleration reach the allocator's reference while the stream
// is fresh; a held reference (the stream stopped, a goto) turns nothing.
TEST(FlightStateMachineTest, AStreamedTurnCarriesItsYawFeedForwardUntilTheStreamStops) {
  FlightStateMachine sm = Hovering();
  Setpoint s;
  s.p = Eigen::Vector3d(0.0, 0.0, 0.8);
  s.yaw = 0.2;
  s.yaw_rate = 0.3;
  s.yaw_acc = -0.1;
  std::string err;
  ASSERT_TRUE(sm.Track(core::Time::AtSeconds(kHoverAt), s, &err)) << err;
  sm.Update(core::Time::AtSeconds(kHoverAt + 0.1), Healthy(0.8), Request::kNone, nullptr);
  EXPECT_DOUBLE_EQ(sm.target().yaw_rate, 0.3);
  EXPECT_DOUBLE_EQ(sm.target().yaw_acc, -0.1);
  sm.Update(core::Time::AtSeconds(kHoverAt + 0.3), Healthy(0.8), Request::kNone, nullptr);
  EXPECT_DOUBLE_EQ(sm.target().yaw_rate, 0.0) << "stream stopped";
  EXPECT_DOUBLE_EQ(sm.target().yaw_acc, 0.0);
  EXPECT_DOUBLE_EQ(sm.target().yaw, 0.2) << "held where the stream stopped";
  ASSERT_TRUE(sm.Track(core::Time::AtSeconds(kHoverAt + 0.4), s, &err)) << err;
  ASSERT_TRUE(sm.Goto(Eigen::Vector3d(0.5, 0.0, 0.8), 1.0, &err)) << err;
  sm.Update(core::Time::AtSeconds(kHoverAt + 0.45), Healthy(0.8), Request::kNone, nullptr);
  EXPECT_DOUBLE_EQ(sm.target().yaw_rate, 0.0) << "a goto steps the yaw";
}

TEST(FlightStateMachineTest, LowBatteryLandsInsteadOfDropping) {
  FlightStateMachine sm = Hovering();
  auto in = Healthy(0.8);
  in.battery_low = true;
  sm.Update(core::Time::AtSeconds(kHoverAt + 0.5), in, Request::kNone, nullptr);
  EXPECT_EQ(sm.state(), delta_msg_FS_LAND);
  EXPECT_EQ(sm.reason(), "failsafe: battery low, landing");
}

TEST(FlightStateMachineTest, TeleopMovesTheReferenceAndItsLossLands) {
  FlightStateMachine sm = Hovering();
  std::string err;
  double t = kHoverAt;
  for (int k = 0; k < 100; ++k, t += 0.01) {
    ASSERT_TRUE(sm.Teleop(core::Time::AtSeconds(t), Eigen::Vector3d(0.2, 0, 0), 0.1, &err)) << err;
    sm.Update(core::Time::AtSeconds(t), Healthy(0.8), Request::kNone, nullptr);
  }
  EXPECT_NEAR(sm.target().p.x(), 0.2, 0.01) << "1 s at 0.2 m/s";
  EXPECT_NEAR(sm.target().yaw, 0.1, 0.01);
  EXPECT_TRUE(sm.teleop_active());
  // Silence for less than the timeout: still hovering (a late packet is not a failure) ...
  for (int k = 0; k < 40; ++k, t += 0.01) sm.Update(core::Time::AtSeconds(t), Healthy(0.8), Request::kNone, nullptr);
  EXPECT_EQ(sm.state(), delta_msg_FS_HOVER);
  // ... past it: land, and say why.
  for (int k = 0; k < 20; ++k, t += 0.01) sm.Update(core::Time::AtSeconds(t), Healthy(0.8), Request::kNone, nullptr);
  EXPECT_EQ(sm.state(), delta_msg_FS_LAND);
  EXPECT_EQ(sm.reason(), "failsafe: teleop lost while it had control, landing");
}

TEST(FlightStateMachineTest, ReleasingTheDeadManStopsWithoutAFailsafe) {
  FlightStateMachine sm = Hovering();
  ASSERT_TRUE(sm.Teleop(core::Time::AtSeconds(kHoverAt), Eigen::Vector3d(0.2, 0, 0), 0.0, nullptr));
  sm.Update(core::Time::AtSeconds(kHoverAt + 0.01), Healthy(0.8), Request::kNone, nullptr);
  sm.ReleaseTeleop();
  const double x = sm.target().p.x();
  for (double t = kHoverAt + 0.02; t < kHoverAt + 2.0; t += 0.01)
    sm.Update(core::Time::AtSeconds(t), Healthy(0.8), Request::kNone, nullptr);
  EXPECT_EQ(sm.state(), delta_msg_FS_HOVER);
  EXPECT_DOUBLE_EQ(sm.target().p.x(), x);
  EXPECT_FALSE(sm.teleop_active());
}

TEST(FlightStateMachineTest, AStallOrABackwardsClockIsReportedWithWhatTheReferenceDid) {
  FlightStateMachine sm;
  sm.Update(core::Time::AtSeconds(5.0), Healthy(), Request::kNone, nullptr);
  EXPECT_EQ(sm.interval_problem(), "") << "the first update has no previous one";
  sm.Update(core::Time::AtSeconds(5.01), Healthy(), Request::kNone, nullptr);
  sm.Update(core::Time::AtSeconds(5.01), Healthy(), Request::kNone, nullptr);
  EXPECT_EQ(sm.interval_problem(), "") << "two updates in one tick";
  sm.Update(core::Time::AtSeconds(5.31), Healthy(), Request::kNone, nullptr);
  EXPECT_EQ(sm.interval_problem(),
            "flight state machine: 0.300 s since the previous update (more than 0.050 s): the reference moved as in "
            "0.05 s");
  sm.Update(core::Time::AtSeconds(5.30), Healthy(), Request::kNone, nullptr);
  EXPECT_EQ(sm.interval_problem(), "flight state machine: time went back by 0.010000 s: taken as zero");
}

}  // namespace
}  // namespace delta::supervision
