#include "delta/estimation/cog_state.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "robot_fixture.hpp"

namespace delta::estimation {
namespace {

// A baselink spinning about z at 1 rad/s, moving at 0.5 m/s along x: the CoG moves with the
// baselink plus w x r, the CoG frame turns with it, and the same rotation rate reads in it.
TEST(CogStateTest, TheCogMovesWithTheBaselinkPlusTheRotationAboutIt) {
  const auto& d = testing::DeltaRobot();
  const auto shape = testing::StandardShape();
  model::Kinematics k(d);
  model::ComputeKinematics(d, k, shape.q, shape.phi);
  PoseEstimate x;
  x.p_W = Eigen::Vector3d(1.0, 2.0, 0.5);
  x.v_W = Eigen::Vector3d(0.5, 0, 0);
  x.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  x.w_B = Eigen::Vector3d(0, 0, 1.0);
  const CogState s = CogStateFromBaselink(x, k);
  const Eigen::Matrix3d R_WB = x.q_WB.toRotationMatrix();
  EXPECT_LT((s.p_WC - (x.p_W + R_WB * k.p_BCo_B)).norm(), 1e-12);
  EXPECT_LT((s.v_WC - x.v_W - R_WB * Eigen::Vector3d(0, 0, 1.0).cross(k.p_BCo_B)).norm(), 1e-12);
  EXPECT_GT(k.p_BCo_B.head<2>().norm(), 0.01) << "the CoG is off the baselink in this shape";
  EXPECT_LT((s.q_WC.toRotationMatrix() - R_WB * k.R_CB.transpose()).norm(), 1e-12);
  EXPECT_NEAR((s.q_WC.toRotationMatrix() * s.w_C - R_WB * x.w_B).norm(), 0.0, 1e-12) << "one rotation, two frames";
}

// Standing (roll pi/2, the links' plane vertical), the lowest point of the frames is well below
// the CoG, and the workspace is the caller's: after rolling (pitch) the contact is elsewhere.
TEST(CogStateTest, TheContactIsBelowTheCogAndFollowsTheAttitude) {
  const auto& d = testing::DeltaRobot();
  const auto shape = testing::StandardShape();
  model::Kinematics ws(d);
  const Eigen::Vector3d p_WC(0, 0, 0.4);
  const Eigen::Matrix3d standing = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const WorldContact level = ContactInWorld(d, ws, shape.q, shape.phi, standing, p_WC);
  ASSERT_TRUE(level.point.valid);
  EXPECT_LT(level.p_W.z(), p_WC.z() - 0.1);
  const Eigen::Matrix3d tilted = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix() * standing;
  const WorldContact t = ContactInWorld(d, ws, shape.q, shape.phi, tilted, p_WC);
  ASSERT_TRUE(t.point.valid);
  EXPECT_GT((t.p_W - level.p_W).norm(), 1e-3);
}

}  // namespace
}  // namespace delta::estimation
