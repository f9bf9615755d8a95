#include "delta/supervision/pre_arm_checks.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace delta::supervision {
namespace {

PreArmInputs Ready() {
  PreArmInputs p;
  p.estimator_healthy = true;
  p.board_status_fresh = p.board_link_up = true;
  p.board_arm = delta_msg_BOARD_DISARMED;
  p.battery_fresh = p.battery_voltage_valid = true;
  p.battery_V = 24.5;
  p.low_voltage_V = 21.0;
  p.joints_expected = 2;
  p.gimbals_expected = 3;
  p.joints_rad = {2.0943951, 2.0943951};
  p.gimbal_count = 3;
  p.joint_lower_rad = -3.1415927;
  p.joint_upper_rad = 2.0943951;
  p.joint_tolerance_rad = 0.01;
  p.allocator_fresh = p.allocator_solving = true;
  return p;
}

TEST(PreArmChecksTest, AllPass) { EXPECT_EQ(FirstFailedPreArmCheck(Ready()), ""); }

TEST(PreArmChecksTest, EachCheckRefusesWithItsName) {
  struct Case {
    const char* expected;
    void (*spoil)(PreArmInputs&);
  };
  const Case cases[] = {
      {"estimator: unhealthy (mocap timeout)",
       [](PreArmInputs& p) { p.estimator_healthy = false, p.estimator_reason = "mocap timeout"; }},
      {"board: no status from the Spinal bridge", [](PreArmInputs& p) { p.board_status_fresh = false; }},
      {"board: link down", [](PreArmInputs& p) { p.board_link_up = false; }},
      {"board: topic 'imu' refused: md5 mismatch",
       [](PreArmInputs& p) { p.board_error = "topic 'imu' refused: md5 mismatch"; }},
      {"board: arm state unknown (no ARM_OFF acknowledged since the bridge started; it is re-sent at 2 Hz)",
       [](PreArmInputs& p) { p.board_arm = delta_msg_BOARD_UNKNOWN; }},
      {"board: still armed (ARM_OFF not acknowledged)", [](PreArmInputs& p) { p.board_arm = delta_msg_BOARD_ARMED; }},
      {"board: force landing (ARM_OFF not acknowledged)",
       [](PreArmInputs& p) { p.board_arm = delta_msg_BOARD_FORCE_LANDING; }},
      {"battery: no voltage reading from the board", [](PreArmInputs& p) { p.battery_fresh = false; }},
      {"battery: 20.40 V below the low-voltage threshold 21.00 V", [](PreArmInputs& p) { p.battery_V = 20.4; }},
      {"servos: 0 joint and 0 gimbal states, the description has 2 and 3",
       [](PreArmInputs& p) { p.joints_rad.clear(), p.gimbal_count = 0; }},
      {"servos: q2 = 2.2 rad outside the joint limits [-3.141593, 2.094395]",
       [](PreArmInputs& p) { p.joints_rad[1] = 2.2; }},
      {"allocator: no fresh flight allocator command", [](PreArmInputs& p) { p.allocator_fresh = false; }},
      {"allocator: the flight allocator does not solve for this shape (stage SLSQP, solver failed)",
       [](PreArmInputs& p) { p.allocator_solving = false, p.allocator_reason = "stage SLSQP, solver failed"; }},
  };
  for (const auto& c : cases) {
    PreArmInputs p = Ready();
    c.spoil(p);
    EXPECT_EQ(FirstFailedPreArmCheck(p), c.expected);
  }
}

// A refused IMU topic starves the estimator too; the refusal is named, not the estimator.
TEST(PreArmChecksTest, ARefusedTopicIsNamedBeforeTheEstimatorItStarves) {
  PreArmInputs p = Ready();
  p.estimator_healthy = false;
  p.estimator_reason = "no IMU yet";
  p.board_refused_topics = 1;
  p.board_error = "negotiation: topic 'imu' (spinal/Imu): md5 mismatch, expected a, received b; topic refused";
  EXPECT_EQ(FirstFailedPreArmCheck(p),
            "board: 1 topic(s) refused in negotiation; negotiation: topic 'imu' (spinal/Imu): md5 mismatch, expected "
            "a, received b; topic refused");
}

TEST(PreArmChecksTest, AJointAtItsLimitWithinTheServoResolutionPasses) {
  PreArmInputs p = Ready();
  p.joints_rad[0] = 2.0943951 + 0.009;
  EXPECT_EQ(FirstFailedPreArmCheck(p), "");
  p.joints_rad[0] = std::nan("");
  EXPECT_NE(FirstFailedPreArmCheck(p).find("servos: q1 = nan"), std::string::npos);
}

}  // namespace
}  // namespace delta::supervision
