#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "delta/control/allocation_frame.hpp"
#include "delta/control/outward_range.hpp"
#include "delta/control/stand_up_profile.hpp"
#include "delta/control/transit_gate.hpp"
#include "delta/control/vectoring_state.hpp"

namespace delta::control {
namespace {

// The paper's stand-up: roll 0 -> pi/2 in t1 = 5 s. Closed-form extremes of the quintic:
// peak rate 15/8 * d/T at mid-time, peak acceleration 10/sqrt(3) * d/T^2 at tau = (3 -+ sqrt 3)/6.
TEST(StandUpProfileTest, MinimumJerkMatchesTheQuinticsClosedFormExtremes) {
  const StandUpProfile p(0.0, M_PI / 2.0, 5.0, StandUpShape::kMinimumJerk);
  double peak_rate = 0, max_acc = -1e9, min_acc = 1e9;
  for (double t = 0.0; t <= 5.0; t += 1e-4) {
    const auto s = p.At(t);
    peak_rate = std::max(peak_rate, s.rate);
    max_acc = std::max(max_acc, s.acceleration);
    min_acc = std::min(min_acc, s.acceleration);
  }
  EXPECT_NEAR(peak_rate, 0.589, 5e-4);
  EXPECT_NEAR(max_acc, 0.363, 5e-4);
  EXPECT_NEAR(min_acc, -0.363, 5e-4);
  EXPECT_NEAR(p.At(2.5).angle, M_PI / 4.0, 1e-12) << "symmetric about mid-time";
  // Rest to rest: zero rate and acceleration at both ends, exact end points.
  for (double t : {0.0, 5.0}) {
    EXPECT_NEAR(p.At(t).rate, 0.0, 1e-12);
  }
  EXPECT_NEAR(p.At(1e-9).acceleration, 0.0, 1e-6);
  EXPECT_NEAR(p.At(5.0 - 1e-9).acceleration, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(p.At(-1.0).angle, 0.0);
  EXPECT_DOUBLE_EQ(p.At(7.0).angle, M_PI / 2.0);
}

TEST(StandUpProfileTest, RateAndAccelerationAreTheDerivativesOfTheAngle) {
  const StandUpProfile p(0.1, 1.4, 3.0, StandUpShape::kMinimumJerk);
  const double h = 1e-6;
  for (double t = 0.05; t < 3.0; t += 0.2) {
    EXPECT_NEAR((p.At(t + h).angle - p.At(t - h).angle) / (2 * h), p.At(t).rate, 1e-6);
    EXPECT_NEAR((p.At(t + h).rate - p.At(t - h).rate) / (2 * h), p.At(t).acceleration, 1e-5);
  }
}

TEST(StandUpProfileTest, LinearHasConstantRateAndBadInputIsRefused) {
  const StandUpProfile p(0.0, M_PI / 2.0, 5.0, StandUpShape::kLinear);
  EXPECT_NEAR(p.At(1.0).rate, M_PI / 10.0, 1e-12);
  EXPECT_NEAR(p.At(1.0).angle, M_PI / 10.0, 1e-12);
  EXPECT_THROW(StandUpProfile(0, 1, 0.0, StandUpShape::kLinear), std::invalid_argument);
  EXPECT_THROW(StandUpProfile(0, NAN, 1.0, StandUpShape::kLinear), std::invalid_argument);
}

TEST(VectoringStateTest, SwitchesToVerticalNearPiOverTwoAndBackWithHysteresis) {
  VectoringStateSwitch s;
  EXPECT_EQ(s.Update(0.0), VectoringState::kStanding);
  EXPECT_EQ(s.Update(M_PI / 2 - 0.25), VectoringState::kStanding);
  EXPECT_EQ(s.Update(M_PI / 2 - 0.19), VectoringState::kVertical) << "within phi_alpha = 0.2 rad";
  EXPECT_EQ(s.Update(M_PI / 2 - 0.21), VectoringState::kVertical) << "inside the hysteresis band";
  EXPECT_EQ(s.Update(M_PI / 2 - 0.23), VectoringState::kStanding);
  EXPECT_EQ(s.Update(-(M_PI / 2 - 0.1)), VectoringState::kVertical) << "standing on the other side: |phi_b| counts";
  EXPECT_EQ(s.Update(M_PI / 2 + 0.15), VectoringState::kVertical) << "overshoot past vertical stays vertical";
}

TEST(VectoringStateTest, ZeroHysteresisIsThePapersRuleAndBadParametersAreRefused) {
  VectoringStateSwitch s({0.2, 0.0});
  EXPECT_EQ(s.Update(M_PI / 2 - 0.199), VectoringState::kVertical);
  EXPECT_EQ(s.Update(M_PI / 2 - 0.201), VectoringState::kStanding);
  EXPECT_THROW(VectoringStateSwitch({0.2, 0.3}), std::invalid_argument);
  EXPECT_THROW(VectoringStateSwitch({0.0, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace delta::control

TEST(PivotRollTest, MeasuredRollUnlessLyingFlatThenTheCommandedSide) {
  using delta::control::PivotRoll;
  EXPECT_DOUBLE_EQ(PivotRoll(0.4, 0.9, 0.5), 0.4);      // tilted: the real attitude
  EXPECT_DOUBLE_EQ(PivotRoll(-0.4, 0.9, 0.5), -0.4);    // even against the command
  EXPECT_DOUBLE_EQ(PivotRoll(-0.001, 0.3, 0.0), 0.02);  // flat: toward the commanded roll
  EXPECT_DOUBLE_EQ(PivotRoll(0.001, -0.3, 0.0), -0.02);
  EXPECT_DOUBLE_EQ(PivotRoll(-0.001, -0.001, 0.2), 0.02);  // commanded roll flat too: its rate
  EXPECT_DOUBLE_EQ(PivotRoll(0.001, 0.001, -0.2), -0.02);
  EXPECT_DOUBLE_EQ(PivotRoll(-0.001, -0.001, 0.0), 0.02);  // nothing commanded: the stand-up side
}

// Standing and rolling through a full turn (the baselink x axis passes the vertical twice, where
// roll-pitch-yaw is singular): the frame stays gravity-aligned, heading = the commanded yaw, and
// moves continuously with the wheel.
TEST(AllocationFrameTest, GravityAlignedAndContinuousThroughTheEulerSingularity) {
  using delta::control::AllocationFrame;
  const double yaw = 0.3;
  Eigen::Matrix3d previous = Eigen::Matrix3d::Zero();
  for (double pitch = 0.0; pitch <= 2.0 * M_PI + 1e-9; pitch += 0.01) {
    const Eigen::Matrix3d R_WB =
        (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(M_PI / 2 - 0.1, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Eigen::Matrix3d R_CB = AllocationFrame(R_WB, yaw, M_PI / 2, 0.0);
    const Eigen::Matrix3d R_WC = R_WB * R_CB.transpose();
    ASSERT_LT((R_WC - Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix()).norm(), 1e-12)
        << "pitch " << pitch;
    if (pitch > 0) {
      ASSERT_LT((R_CB - previous).norm(), 0.02) << "continuous at pitch " << pitch;
    }
    previous = R_CB;
  }
}

TEST(AllocationFrameTest, LyingFlatPivotsOnTheCommandedSide) {
  using delta::control::AllocationFrame;
  const Eigen::Matrix3d flat = Eigen::AngleAxisd(-0.001, Eigen::Vector3d::UnitX()).toRotationMatrix();
  // Commanded up (+roll): the frame is that of roll +0.02, so the lowest point is on the -y side.
  const Eigen::Matrix3d up = AllocationFrame(flat, 0.0, 0.3, 0.0);
  EXPECT_NEAR(std::atan2(up(2, 1), up(2, 2)), 0.02, 1e-12);
  const Eigen::Matrix3d down = AllocationFrame(flat, 0.0, -0.3, 0.0);
  EXPECT_NEAR(std::atan2(down(2, 1), down(2, 2)), -0.02, 1e-12);
  // Tilted beyond the flat band: the measured attitude itself.
  const Eigen::Matrix3d tilted = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_LT((AllocationFrame(tilted, 0.0, -0.3, 0.0) - tilted).norm(), 1e-12);
}

namespace delta::control {
namespace {

// The outward range: [0, pi] until a release; released, widened inward by 1.75 rad on either side
// (less than a whole turn); afterwards it starts where the rotors are (on their winding) and
// tightens back at its rate.
TEST(OutwardRangeTest, WidenedWhileManipulatingAndBroughtBackAtItsRate) {
  OutwardRange range(0.5);
  Eigen::VectorXd lo, hi;
  const Eigen::Vector3d outward(1.5, 1.6, 1.4);
  ASSERT_TRUE(range.Update(false, outward, 0.01, lo, hi));
  EXPECT_TRUE(lo.isZero());
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3d::Constant(M_PI)));
  EXPECT_FALSE(range.returning());
  ASSERT_TRUE(range.Update(true, outward, 0.01, lo, hi));
  EXPECT_NEAR(lo[1], -1.75, 1e-12) << "widened inward on the winding, less than a turn";
  EXPECT_NEAR(hi[1], M_PI + 1.75, 1e-12);
  // The winding is the one at the start of the release, whatever the rotors do meanwhile.
  range.Update(true, Eigen::Vector3d(1.5, -1.0, 1.4), 0.01, lo, hi);
  EXPECT_NEAR(lo[1], -1.75, 1e-12);
  // Rotor 2 turned inward by 0.4 rad, one turn up (multi-turn gimbal).
  const Eigen::Vector3d after(1.5, 2 * M_PI - 0.4, 1.4);
  ASSERT_TRUE(range.Update(false, after, 0.01, lo, hi));
  EXPECT_NEAR(lo[1], 2 * M_PI - 0.4, 1e-12) << "starts where the rotor is, on its winding";
  EXPECT_NEAR(hi[1], 3 * M_PI, 1e-12);
  EXPECT_NEAR(lo[0], 0.0, 1e-12);
  EXPECT_TRUE(range.returning());
  for (int k = 0; k < 40; ++k) range.Update(false, after, 0.01, lo, hi);
  EXPECT_NEAR(lo[1], 2 * M_PI - 0.2, 1e-9) << "0.5 rad/s for 0.4 s";
  for (int k = 0; k < 100; ++k) range.Update(false, after, 0.01, lo, hi);
  EXPECT_NEAR(lo[1], 2 * M_PI, 1e-12);
  EXPECT_FALSE(range.returning());
}

TEST(TransitGateTest, FullThrustOnTargetNoneHalfATurnAwayOnAnyWinding) {
  EXPECT_DOUBLE_EQ(TransitShare(0.0, 10.0), 1.0);
  EXPECT_GT(TransitShare(0.1, 10.0), 0.95);
  EXPECT_NEAR(TransitShare(0.37, 10.0), 0.5, 0.03);
  EXPECT_LT(TransitShare(1.1, 10.0), 0.01);
  EXPECT_DOUBLE_EQ(TransitShare(M_PI, 10.0), 0.0);  // the far side: would push the wrong way
  EXPECT_NEAR(TransitShare(2.0 * M_PI + 0.05, 10.0), TransitShare(0.05, 10.0), 1e-12);  // a whole turn is no error
  EXPECT_DOUBLE_EQ(TransitShare(2.5, 0.0), 1.0);                                        // sharpness 0: no gate
  // The flip door_open showed: rotor 2 commanded from 1.53 to 4.66 rad at 11 N is held off,
  // the others (on target) keep their thrust; the gated rotor is named.
  Eigen::VectorXd thrust(3), commanded(3), measured(3);
  thrust << 7.7, 11.0, 0.9;
  commanded << 1.65, 4.66, -0.74;
  measured << 1.63, 1.53, -0.74;
  EXPECT_EQ(GateThrustInTransit(commanded, measured, 10.0, thrust), 0b010u);
  EXPECT_NEAR(thrust[0], 7.7, 0.02);
  EXPECT_LT(thrust[1], 1e-6);
  EXPECT_DOUBLE_EQ(thrust[2], 0.9);
}

}  // namespace
}  // namespace delta::control
