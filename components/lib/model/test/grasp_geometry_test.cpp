#include "delta/model/grasp_geometry.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot_fixture.hpp"

namespace delta::model {
namespace {

using ::testing::HasSubstr;

// The paper's box is 0.20 m long: the shape that closes the end links to it, and back.
TEST(GraspGeometryTest, EqualJointsCloseTheEndLinksToTheGapAndBack) {
  const RobotDescription d = ::delta::testing::DeltaRobot();
  std::string why;
  for (double gap : {0.12, 0.20, 0.35}) {
    const auto q = EqualJointsForGap(d, gap, &why);
    ASSERT_TRUE(q.has_value()) << why;
    EXPECT_NEAR(EndLinkGap(d, *q), gap, 1e-6);
    EXPECT_NEAR((*q)[0], (*q)[1], 1e-12);
    EXPECT_GE((*q)[0], 0.0) << "folded inward, towards the standard triangle";
    EXPECT_LE((*q)[0], d.joint.upper_rad);
  }
  // A narrower gap needs the joints folded further.
  EXPECT_GT((*EqualJointsForGap(d, 0.12, &why))[0], (*EqualJointsForGap(d, 0.35, &why))[0]);
}

// The grasp faces are the contact frames' free ends (the band's inner corners), which close the
// standard shape into the wheel: there they meet (the links' tips stay 4 cm apart, the links differ in length).
TEST(GraspGeometryTest, TheStandardShapeClosesTheFramesOnEachOther) {
  const RobotDescription d = ::delta::testing::DeltaRobot();
  const Eigen::VectorXd standard = Eigen::VectorXd::Constant(d.joint_count(), 2.0 * M_PI / 3.0);
  EXPECT_LT(EndLinkGap(d, standard), 1e-3);
  Kinematics k(d);
  ComputeKinematics(d, k, Eigen::VectorXd::Constant(d.joint_count(), 1.9), Eigen::VectorXd::Zero(d.link_count()));
  const Eigen::Vector3d tip1 = k.p_CL_C[0];
  EXPECT_NEAR((FirstGraspFace(d, k) - tip1).norm(), std::hypot(0.0945, 0.0352), 1e-3) << "link 1's frame end, inside";
  EXPECT_NEAR(EndLinkGap(d, Eigen::VectorXd::Constant(d.joint_count(), 1.9)), 0.2136, 1e-3);
}

TEST(GraspGeometryTest, AGapTheLinksCannotCloseToIsRefusedWithTheRange) {
  const RobotDescription d = ::delta::testing::DeltaRobot();
  std::string why;
  EXPECT_FALSE(EqualJointsForGap(d, 5.0, &why).has_value());
  EXPECT_THAT(why, HasSubstr("a gap of 5.000 m between the end links is out of reach"));
  EXPECT_FALSE(EqualJointsForGap(d, -0.1, &why).has_value());
  EXPECT_FALSE(EqualJointsForGap(d, std::nan(""), &why).has_value());
}

// A 0.2 kg object in the grasp: the mass adds up, the bodies' moments about the new CoG vanish,
// the rotors and links move with the CoG, and the inertia is the parallel-axis sum.
TEST(GraspGeometryTest, AnAttachedPointMassMovesTheCogAndAddsItsInertia) {
  const RobotDescription d = ::delta::testing::DeltaRobot();
  std::string why;
  const Eigen::VectorXd q = *EqualJointsForGap(d, 0.18, &why);
  Kinematics k(d);
  ComputeKinematics(d, k, q, Eigen::VectorXd::Zero(d.link_count()));
  const Kinematics before = k;
  const Eigen::Vector3d p = GraspCentre(d, k);
  AttachPointMass(k, 0.2, p);
  EXPECT_NEAR(k.mass_kg, before.mass_kg + 0.2, 1e-12);
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (size_t b = 0; b < k.body_mass_kg.size(); ++b) moment += k.body_mass_kg[b] * k.p_CBodyCom_C[b];
  EXPECT_LT(moment.norm(), 1e-9) << "the CoG frame's origin is the CoG with the object";
  const Eigen::Vector3d shift = 0.2 * p / k.mass_kg;
  EXPECT_LT((k.p_CRotor_C[1] - (before.p_CRotor_C[1] - shift)).norm(), 1e-12);
  const Eigen::Vector3d r = p - shift;
  const Eigen::Matrix3d expected =
      before.I_C + before.mass_kg * (shift.squaredNorm() * Eigen::Matrix3d::Identity() - shift * shift.transpose()) +
      0.2 * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  EXPECT_LT((k.I_C - expected).norm(), 1e-12);
  EXPECT_GT(k.I_C.trace(), before.I_C.trace());
}

}  // namespace
}  // namespace delta::model
