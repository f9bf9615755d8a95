#include "delta/model/rolling_jacobian.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "robot_fixture.hpp"
#include "test_domain.hpp"

namespace delta::model {
namespace {

// Standing shapes (link plane vertical) seen in the paper's ground manipulation, one per row:
// q1, q2, pitch of the CoG frame.
const double kShapes[][3] = {
    {2 * M_PI / 3, 2 * M_PI / 3, 0.0}, {M_PI / 2, 2.0, 0.3}, {1.2, 1.6, -0.5}, {0.3, 2.4, 1.0}};

struct Standing {
  Kinematics k;
  ContactPoint c;
  Eigen::Vector3d tip;  // end effector: the far end of the last link
};

Standing Stand(const double* s) {
  const auto& d = ::delta::testing::DeltaRobot();
  Standing st{Kinematics(d), {}, {}};
  Eigen::VectorXd q(2);
  q << s[0], s[1];
  ComputeKinematics(d, st.k, q, Eigen::VectorXd::Zero(3), M_PI / 2, s[2]);
  st.c = ComputeContactPoint(d, st.k);
  const int last = d.link_count() - 1;
  st.tip = st.k.R_CL[last] * Eigen::Vector3d(d.links[last].length_m, 0, 0) + st.k.p_CL_C[last];
  return st;
}

// The exact finite roll by dtheta: the arc centre travels r dtheta along the ground (no slip)
// while the body turns by dtheta about the arc normal.
Eigen::Vector3d Rolled(const RobotDescription& d, const Standing& st, const Eigen::Vector3d& p, double dtheta) {
  const Eigen::Vector3d n = st.k.R_CL[st.c.link].col(2);
  const Eigen::Vector3d o = ArcCentre(d, st.k, st.c.link);
  const double r = d.links[st.c.link].arc.radius_m;
  const Eigen::Vector3d travel = n.cross(o - st.c.p_C).normalized();
  return o + r * dtheta * travel + Eigen::AngleAxisd(dtheta, n) * (p - o);
}

TEST(RollingJacobianTest, ThetaColumnMatchesAnExactNoSlipRoll) {
  const auto& d = ::delta::testing::DeltaRobot();
  for (const auto& s : kShapes) {
    const Standing st = Stand(s);
    ASSERT_TRUE(st.c.valid);
    ASSERT_FALSE(st.c.degenerate);
    const RollingJacobian J = ComputeRollingJacobian(d, st.k, st.c, d.link_count() - 1, st.tip);
    const double h = 1e-6;
    const Eigen::Vector3d fd = (Rolled(d, st, st.tip, h) - Rolled(d, st, st.tip, -h)) / (2 * h);
    EXPECT_LT((J.J_theta - fd).norm(), 1e-7)
        << s[0] << " " << s[1] << " fd " << fd.transpose() << " J " << J.J_theta.transpose();
    // The arc centre travels horizontally at the frame radius per radian (the paper's r dtheta).
    const RollingJacobian Jo = ComputeRollingJacobian(d, st.k, st.c, st.c.link, ArcCentre(d, st.k, st.c.link));
    EXPECT_NEAR(Jo.J_theta.norm(), d.links[st.c.link].arc.radius_m, 1e-9);
    EXPECT_NEAR(Jo.J_theta.z(), 0.0, 1e-9);
    // The material point at the contact does not move.
    EXPECT_LT(ComputeRollingJacobian(d, st.k, st.c, st.c.link, st.c.p_C).J_theta.norm(), 1e-12);
  }
}

TEST(RollingJacobianTest, JointColumnsHoldTheContactingLink) {
  const auto& d = ::delta::testing::DeltaRobot();
  const int last = d.link_count() - 1;
  for (const auto& s : kShapes) {
    const Standing st = Stand(s);
    const RollingJacobian J = ComputeRollingJacobian(d, st.k, st.c, last, st.tip);
    ASSERT_EQ(J.J_q.cols(), d.joint_count());
    const int cl = st.c.link;
    const Eigen::Vector3d tip_L = st.k.R_CL[last].transpose() * (st.tip - st.k.p_CL_C[last]);
    for (int j = 0; j < d.joint_count(); ++j) {
      // Move joint j, then put the contacting link back where it was: the tip moved by J_q dq.
      auto held = [&](double dq) {
        Kinematics k(d);
        Eigen::VectorXd q(2);
        q << s[0], s[1];
        q[j] += dq;
        ComputeKinematics(d, k, q, Eigen::VectorXd::Zero(3), M_PI / 2, s[2]);
        const Eigen::Vector3d tip = k.R_CL[last] * tip_L + k.p_CL_C[last];
        const Eigen::Vector3d in_contact_link = k.R_CL[cl].transpose() * (tip - k.p_CL_C[cl]);
        return Eigen::Vector3d(st.k.R_CL[cl] * in_contact_link + st.k.p_CL_C[cl]);
      };
      const double h = 1e-6;
      const Eigen::Vector3d fd = (held(h) - held(-h)) / (2 * h);
      EXPECT_LT((J.J_q.col(j) - fd).norm(), 1e-7) << "joint " << j << " shape " << s[0] << " " << s[1];
    }
    // A point on the contacting link itself does not move with the joints.
    EXPECT_LT(ComputeRollingJacobian(d, st.k, st.c, cl, st.tip).J_q.norm(), 1e-12);
  }
}

// One pseudo-inverse step of the paper's IK, [dtheta; dq] = [J_theta J_q]^# dp, applied to the
// real geometry (joints moved with the contacting link held, then an exact no-slip roll) brings
// the tip to a nearby in-plane target up to second-order terms.
TEST(RollingJacobianTest, PseudoInverseStepReachesANearbyTargetToFirstOrder) {
  const auto& d = ::delta::testing::DeltaRobot();
  const int last = d.link_count() - 1;
  const double* s = kShapes[1];
  const Standing st = Stand(s);
  const int cl = st.c.link;
  const RollingJacobian J = ComputeRollingJacobian(d, st.k, st.c, last, st.tip);
  Eigen::Matrix3d A;
  A << J.J_theta, J.J_q;
  const Eigen::Vector3d tip_L = st.k.R_CL[last].transpose() * (st.tip - st.k.p_CL_C[last]);
  for (double size : {1e-3, 1e-2}) {
    const Eigen::Vector3d dp = size * (st.k.R_CL[cl] * Eigen::Vector3d(1.0, -0.5, 0.0));
    const Eigen::Vector3d step = A.completeOrthogonalDecomposition().pseudoInverse() * dp;
    Kinematics k(d);
    Eigen::VectorXd q(2);
    q << s[0] + step[1], s[1] + step[2];
    ComputeKinematics(d, k, q, Eigen::VectorXd::Zero(3), M_PI / 2, s[2]);
    const Eigen::Vector3d tip = k.R_CL[last] * tip_L + k.p_CL_C[last];
    const Eigen::Vector3d held = st.k.R_CL[cl] * (k.R_CL[cl].transpose() * (tip - k.p_CL_C[cl])) + st.k.p_CL_C[cl];
    const Eigen::Vector3d reached = Rolled(d, st, held, step[0]);
    const double err = (reached - (st.tip + dp)).norm();
    EXPECT_LT(err, 20.0 * size * size) << "step " << size << ": second-order error only";
    EXPECT_LT(err, 0.1 * dp.norm()) << "step " << size;
  }
  EXPECT_LT(std::abs(J.axis_C.dot(J.J_theta)), 1e-12) << "rolling moves the tip within the link plane";
}

TEST(RollingJacobianTest, RefusesAFlatArcAndABadLink) {
  const auto& d = ::delta::testing::DeltaRobot();
  Kinematics k(d);
  ComputeKinematics(d, k, d.standard_joint_angles_rad, Eigen::VectorXd::Zero(3));
  const ContactPoint flat = ComputeContactPoint(d, k);
  ASSERT_TRUE(flat.degenerate);
  EXPECT_THROW(ComputeRollingJacobian(d, k, flat, 0, Eigen::Vector3d::Zero()), std::invalid_argument);
  const Standing st = Stand(kShapes[0]);
  EXPECT_THROW(ComputeRollingJacobian(d, st.k, st.c, 3, st.tip), std::invalid_argument);
  EXPECT_THROW(ComputeRollingJacobian(d, st.k, ContactPoint{}, 0, st.tip), std::invalid_argument);
}

}  // namespace
}  // namespace delta::model
