#include "delta/model/exerted_force.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "delta/model/contact.hpp"
#include "delta/model/end_effector.hpp"
#include "robot_fixture.hpp"

namespace delta::model {
namespace {

// Standing on an end link's frame in a reaching shape, rotors turned various ways: the thrusts
// that balance gravity and a known push at the end effector are built from the moment map, and
// the estimate has to find that push from them.
class ExertedForceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ComputeKinematics(d_, k_, Eigen::Vector2d(1.2, 0.6), phi_, M_PI / 2, 0.05);
    contact_ = ComputeContactPoint(d_, k_);
    ASSERT_TRUE(contact_.valid);
    geometry_ = MakeRotorGeometry(d_, k_, contact_.p_C);
    ee_ = k_.R_CL[2] * EndEffectorL(d_, 2) + k_.p_CL_C[2];
  }
  // Thrusts whose moment about the contact, with gravity's, is balanced by the reaction to
  // `exerted` at the end effector, plus `extra` (a moment no force there explains).
  Eigen::VectorXd BalancingThrusts(const Eigen::Vector3d& exerted, const Eigen::Vector3d& extra) const {
    Eigen::Matrix3d A;
    for (int i = 0; i < 3; ++i) {
      const Eigen::VectorXd unit = Eigen::VectorXd::Unit(3, i);
      A.col(i) = MomentAboutReference(geometry_, unit, phi_);
    }
    const Eigen::Vector3d gravity_moment = (-contact_.p_C).cross(k_.mass_kg * g_);
    return A.lu().solve(-gravity_moment + (ee_ - contact_.p_C).cross(exerted) + extra);
  }
  RobotDescription d_ = ::delta::testing::DeltaRobot();
  Kinematics k_{d_};
  Eigen::VectorXd phi_ = Eigen::Vector3d(1.3, 1.7, 1.5);
  Eigen::Vector3d g_{0.0, 0.0, -9.80665};
  ContactPoint contact_;
  RotorGeometry geometry_;
  Eigen::Vector3d ee_;
};

TEST_F(ExertedForceTest, APushAcrossTheLineFromTheContactIsRecovered) {
  const Eigen::Vector3d r = ee_ - contact_.p_C;
  // 7 N sideways (the door's push) and 3 N of it downwards, both across r.
  const Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(r).normalized();
  const Eigen::Vector3d down = r.cross(side).normalized();
  const Eigen::Vector3d push = 7.0 * side + 3.0 * down;
  const ExertedForce e = EstimateExertedForce(geometry_, BalancingThrusts(push, Eigen::Vector3d::Zero()), phi_,
                                              contact_.p_C, ee_, k_.mass_kg * g_);
  EXPECT_LT((e.force_C - push).norm(), 1e-9) << e.force_C.transpose() << " for " << push.transpose();
  EXPECT_NEAR(e.unexplained_Nm, 0.0, 1e-9);
  // Without a push the thrusts balance gravity alone: nothing is exerted.
  const ExertedForce none =
      EstimateExertedForce(geometry_, BalancingThrusts(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), phi_,
                           contact_.p_C, ee_, k_.mass_kg * g_);
  EXPECT_LT(none.force_C.norm(), 1e-9);
}

TEST_F(ExertedForceTest, AMomentAlongTheLineIsReportedNotTurnedIntoAForce) {
  const Eigen::Vector3d r_hat = (ee_ - contact_.p_C).normalized();
  const Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(r_hat).normalized();
  const ExertedForce e = EstimateExertedForce(geometry_, BalancingThrusts(5.0 * side, 0.3 * r_hat), phi_, contact_.p_C,
                                              ee_, k_.mass_kg * g_);
  EXPECT_LT((e.force_C - 5.0 * side).norm(), 1e-9);
  EXPECT_NEAR(e.unexplained_Nm, -0.3, 1e-9) << "the thrusts' extra moment along r, unbalanced";
  // A squeeze along r moves no moment: the least-squares force has no component there.
  EXPECT_NEAR(e.force_C.dot(r_hat), 0.0, 1e-9);
}

TEST_F(ExertedForceTest, APointAtTheContactExplainsNothing) {
  const ExertedForce e =
      EstimateExertedForce(geometry_, Eigen::Vector3d(5, 5, 5), phi_, contact_.p_C, contact_.p_C, k_.mass_kg * g_);
  EXPECT_EQ(e.force_C, Eigen::Vector3d::Zero());
  EXPECT_GT(e.unexplained_Nm, 0.0);
}

}  // namespace
}  // namespace delta::model
