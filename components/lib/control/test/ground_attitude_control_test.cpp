#include "delta/control/ground_attitude_control.hpp"

#include <Eigen/Core>
#include <gtest/gtest.h>

namespace delta::control {
namespace {

// The parallel-axis theorem: a contact 0.4 m below the CoG adds m r^2 about the two horizontal
// axes and nothing about the vertical; the gyroscopic term vanishes for a spin about a principal axis.
TEST(GroundAttitudeLawTest, InertiaAboutTheContactIsTheParallelAxisShift) {
  const Eigen::Matrix3d I_C = Eigen::Vector3d(0.10, 0.12, 0.20).asDiagonal();
  const Eigen::Matrix3d I_cp = InertiaAboutContact(I_C, 3.65, Eigen::Vector3d(0, 0, -0.4));
  EXPECT_NEAR(I_cp(0, 0), 0.10 + 3.65 * 0.16, 1e-12);
  EXPECT_NEAR(I_cp(1, 1), 0.12 + 3.65 * 0.16, 1e-12);
  EXPECT_NEAR(I_cp(2, 2), 0.20, 1e-12);
  EXPECT_NEAR((I_cp - I_cp.transpose()).norm(), 0.0, 1e-15);
  const Eigen::Vector3d alpha(1.0, -2.0, 0.5);
  EXPECT_LT((PivotTorque(I_cp, alpha, Eigen::Vector3d(0, 0, 3.0)) - I_cp * alpha).norm(), 1e-12);
  EXPECT_GT(PivotTorque(I_cp, Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0, 1.0)).norm(), 1e-3)
      << "off-axis spin: w x I w";
}

}  // namespace
}  // namespace delta::control

namespace delta::control {
namespace {

// Changing the integral gains (LOCOMOTION -> MANIPULATION: roll 0.1 -> 6) keeps the output where
// it was on the axes where both gains act; an axis that had no integral gain keeps its state.
TEST(PidTest, RescalingTheIntegralOnAGainChangeLeavesNoStep) {
  PidGains before, after;
  before.i = Eigen::Vector3d(0.1, 0.0, 2.0);
  after.i = Eigen::Vector3d(6.0, 0.0, 6.0);
  Pid3 pid;
  const Eigen::Vector3d e(0.2, -0.1, 0.05);
  for (int k = 0; k < 100; ++k) pid.Update(before, e, Eigen::Vector3d::Zero(), 0.01);
  const Eigen::Vector3d state = pid.integral();
  const Eigen::Vector3d u_before = pid.Update(before, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01);
  pid.RescaleIntegral(before.i, after.i);
  const Eigen::Vector3d u_after = pid.Update(after, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01);
  EXPECT_NEAR(u_after.x(), u_before.x(), 1e-12);
  EXPECT_NEAR(u_after.z(), u_before.z(), 1e-12);
  EXPECT_GT(std::abs(u_before.x()), 0.01);  // there was something to carry over
  EXPECT_DOUBLE_EQ(pid.integral().y(), state.y());
}

}  // namespace
}  // namespace delta::control
