#include "delta/ik/ground_ik.hpp"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "delta/ik/ground_ik_slsqp.hpp"
#include "delta/model/contact.hpp"
#include "delta/model/joint_torque.hpp"
#include "delta/model/rolling_jacobian.hpp"
#include "robot_fixture.hpp"

namespace delta::ik {
namespace {

using ::delta::testing::DeltaRobot;

// Random states that keep the contact on its arc and the other links off the floor.
std::vector<GroundIkState> ValidStates(const GroundIk& ik, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<GroundIkState> out;
  while (static_cast<int>(out.size()) < count) {
    GroundIkState s{-1.2 + 2.4 * u(rng), Eigen::VectorXd(2)};
    s.q << 2.0944 * u(rng), 2.0944 * u(rng);
    if (ik.CheckState(s).empty()) out.push_back(s);
  }
  return out;
}

class GroundIkTest : public ::testing::TestWithParam<int> {  // the contacting link: 0 or 2
 protected:
  PlanarChain chain_{DeltaRobot()};
  GroundIk ik_{chain_, GetParam(), 2 - GetParam()};
};

TEST(PlanarChainTest, MatchesTheModelsForwardKinematics) {
  const auto& d = DeltaRobot();
  const PlanarChain chain(d);
  model::Kinematics k(d);
  PlanarPose pose;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 2.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = Eigen::Vector2d(u(rng), u(rng));
    model::ComputeKinematics(d, k, q, Eigen::VectorXd::Zero(3));
    chain.Pose(q, pose);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d o = k.X_BL[i].translation();
      EXPECT_NEAR((pose.origin[i] - o.head<2>()).norm(), 0.0, 1e-12) << "link " << i;
      EXPECT_NEAR(o.z(), 0.0, 1e-12) << "the chain is planar";
      const Eigen::Vector3d x = k.X_BL[i].linear().col(0);
      EXPECT_NEAR(std::remainder(pose.angle_rad[i] - std::atan2(x.y(), x.x()), 2 * M_PI), 0.0, 1e-12);
    }
  }
}

TEST_P(GroundIkTest, JacobianMatchesCentralDifferences) {
  for (const auto& s : ValidStates(ik_, 40, 11)) {
    const Eigen::MatrixXd J = ik_.Jacobian(s);
    for (int v = 0; v < 3; ++v) {
      GroundIkState a = s, b = s;
      const double h = 1e-6;
      if (v == 0) {
        a.psi_rad += h, b.psi_rad -= h;
      } else {
        a.q[v - 1] += h, b.q[v - 1] -= h;
      }
      const Eigen::Vector2d fd = (ik_.EndEffector(a) - ik_.EndEffector(b)) / (2 * h);
      EXPECT_NEAR((J.col(v) - fd).norm(), 0.0, 1e-7) << "variable " << v;
    }
  }
}

// The same standing robot through the model: the CoG frame aligned with the world
// (R_WB = Ry(pitch) Rx(pi/2)), the contact as the lowest arc point, the rolling Jacobian.
TEST_P(GroundIkTest, AgreesWithTheModelsContactAndRollingJacobian) {
  const auto& d = DeltaRobot();
  model::Kinematics k(d);
  for (const auto& s : ValidStates(ik_, 30, 17)) {
    const double pitch = ik_.BaselinkPitch(s);
    model::ComputeKinematics(d, k, s.q, Eigen::VectorXd::Zero(3), M_PI / 2, pitch);
    const model::ContactPoint c = model::ComputeContactPoint(d, k);
    ASSERT_TRUE(c.valid);
    ASSERT_EQ(c.link, ik_.contact_link()) << "the other links are off the floor";
    const int ee = ik_.ee_link();
    const Eigen::Vector3d tip_L = ee == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(d.links[ee].length_m, 0, 0);
    const Eigen::Vector3d p = k.R_CL[ee] * tip_L + k.p_CL_C[ee];
    // End effector relative to the contact, x forward and z up in both.
    const Eigen::Vector2d rel = ik_.EndEffector(s) - ik_.ContactPoint(s);
    EXPECT_NEAR((rel - Eigen::Vector2d((p - c.p_C).x(), (p - c.p_C).z())).norm(), 0.0, 1e-9);
    EXPECT_NEAR((p - c.p_C).y(), 0.0, 1e-9) << "the links stand in the x-z plane";
    const model::RollingJacobian rj = model::ComputeRollingJacobian(d, k, c, ee, p);
    const Eigen::MatrixXd J = ik_.Jacobian(s);
    EXPECT_NEAR((J.col(0) - Eigen::Vector2d(rj.J_theta.x(), rj.J_theta.z())).norm(), 0.0, 1e-9) << "d/dpsi";
    for (int j = 0; j < 2; ++j)
      EXPECT_NEAR((J.col(1 + j) - Eigen::Vector2d(rj.J_q(0, j), rj.J_q(2, j))).norm(), 0.0, 1e-9) << "joint " << j;
  }
}

TEST_P(GroundIkTest, BaselinkPitchRoundTrips) {
  for (const auto& s : ValidStates(ik_, 20, 5)) {
    const GroundIkState back = ik_.FromBaselinkPitch(ik_.BaselinkPitch(s), s.q);
    EXPECT_NEAR(back.psi_rad, s.psi_rad, 1e-12);
  }
}

// Every reachable target (the end effector of a valid state) is reached from the standing
// circle shape, within the bounds, in a few iterations.
TEST_P(GroundIkTest, ReachesEveryReachableTargetWithinTheBounds) {
  const GroundIkState start{0.0, DeltaRobot().standard_joint_angles_rad};  // the wheel, on mid-arc
  int worst_iterations = 0;
  for (const auto& goal : ValidStates(ik_, 300, 23)) {
    const Eigen::Vector2d target = ik_.EndEffector(goal);
    const GroundIkResult r = ik_.Solve(start, target);
    ASSERT_TRUE(r.ok) << r.reason << " target " << target.transpose();
    EXPECT_LE((ik_.EndEffector(r.state) - target).norm(), ik_.config().tolerance_m);
    EXPECT_EQ(ik_.CheckState(r.state), "");
    worst_iterations = std::max(worst_iterations, r.iterations);
  }
  EXPECT_LE(worst_iterations, 13 * ik_.config().max_iterations) << "the start and at most the 12 restart seeds";
}

// In the loop the target moves a little per cycle from the last solution: one descent, a few
// iterations.
TEST_P(GroundIkTest, ANearbyTargetConvergesInAFewIterationsWithoutRestarts) {
  GroundIkConfig no_restarts;
  no_restarts.restarts = false;
  const GroundIk ik(chain_, GetParam(), 2 - GetParam(), no_restarts);
  int worst = 0, solved = 0, tried = 0;
  for (const auto& s : ValidStates(ik, 200, 29)) {
    const Eigen::Vector2d target = ik.EndEffector(s) + Eigen::Vector2d(0.01, -0.01);  // 14 mm away
    const GroundIkResult r = ik.Solve(s, target);
    ++tried;
    if (!r.ok) continue;  // near a bound the nudged target may be out of reach
    ++solved;
    worst = std::max(worst, r.iterations);
  }
  EXPECT_GE(solved, tried * 9 / 10);
  EXPECT_LE(worst, 8);
}

TEST_P(GroundIkTest, RefusesTargetsOutOfReachOrNotFiniteWithTheReason) {
  const GroundIkState start{0.0, DeltaRobot().standard_joint_angles_rad};  // the wheel, on mid-arc
  const GroundIkResult far = ik_.Solve(start, Eigen::Vector2d(0.2, 2.5));
  EXPECT_FALSE(far.ok);
  EXPECT_NE(far.reason.find("out of reach"), std::string::npos) << far.reason;
  EXPECT_GT(far.residual_m, 0.5);
  EXPECT_EQ(ik_.CheckState(far.state), "") << "the closest pose found is itself valid";
  const GroundIkResult nan = ik_.Solve(start, Eigen::Vector2d(std::nan(""), 0.5));
  EXPECT_FALSE(nan.ok);
  EXPECT_EQ(nan.reason, "end-effector target is not finite");
  // Into the floor: a pose exists for the point only with a link below the floor.
  const GroundIkResult floor = ik_.Solve(start, Eigen::Vector2d(0.5, -0.05));
  EXPECT_FALSE(floor.ok);
  EXPECT_FALSE(floor.reason.empty());
}

// The original drops the whole step when one joint would leave its range; here the joint
// stops at its limit and the others carry the rest.
TEST_P(GroundIkTest, AJointAtItsLimitStopsThereAndTheOthersCarryTheStep) {
  GroundIkConfig tight;
  tight.q_lower = Eigen::Vector2d(0.0, 0.0);
  tight.q_upper = Eigen::Vector2d(2.0944, 2.0944);
  const GroundIk ik(chain_, GetParam(), 2 - GetParam(), tight);
  const GroundIkState start{0.0, Eigen::Vector2d(2.0944, 2.0944)};
  // Further out along the end effector's way when both joints open: joint limits bind at once.
  const Eigen::Vector2d p0 = ik.EndEffector(start);
  GroundIkState opened = start;
  opened.q << 2.0944, 1.6;
  const GroundIkResult r = ik.Solve(start, ik.EndEffector(opened));
  ASSERT_TRUE(r.ok) << r.reason << " from " << p0.transpose();
  EXPECT_LE(r.state.q.maxCoeff(), 2.0944 + 1e-12);
  EXPECT_GE(r.state.q.minCoeff(), -1e-12);
}

// The hand-written solver against the NLopt SLSQP reference from the same start: where the
// reference reaches a target the solver does too, and the solver's answer is as close.
TEST_P(GroundIkTest, AgreesWithTheSlsqpReference) {
  const GroundIkState start{0.0, DeltaRobot().standard_joint_angles_rad};
  int reference_ok = 0;
  for (const auto& goal : ValidStates(ik_, 100, 31)) {
    const Eigen::Vector2d target = ik_.EndEffector(goal);
    const GroundIkResult ours = ik_.Solve(start, target);
    const GroundIkResult ref = SolveGroundIkSlsqp(ik_, start, target);
    if (ref.ok) {
      ++reference_ok;
      EXPECT_TRUE(ours.ok) << ours.reason;
    }
    EXPECT_LE(ours.residual_m, ref.residual_m + 1e-4) << target.transpose();
  }
  EXPECT_GE(reference_ok, 50) << "the reference is a real one";
}

// The guard's far end: on the arc, beyond the free end and farther from the link's joint; the
// IK for that point has the same structure (a point rigid with the end link), so its Jacobian
// matches central differences and a solve puts that point, not the free end, on the target.
TEST_P(GroundIkTest, TheGuardEndIsTheEndEffectorWhenAsked) {
  const int ee = 2 - GetParam();
  const PlanarLink& l = chain_.link(ee);
  const Eigen::Vector2d guard = chain_.EePointL(ee, EePoint::kGuardEnd);
  const Eigen::Vector2d free_end = chain_.EePointL(ee, EePoint::kFreeEnd);
  const Eigen::Vector2d joint(ee == 0 ? l.length_m : 0.0, 0.0);
  EXPECT_NEAR((guard - l.arc_centre_L).norm(), l.arc_radius_m, 1e-12) << "on the arc";
  EXPECT_GT((guard - joint).norm(), (free_end - joint).norm() + 0.05) << "beyond the free end";
  GroundIkConfig c;
  c.ee_point = EePoint::kGuardEnd;
  const GroundIk guarded(chain_, GetParam(), ee, c);
  PlanarPose pose;
  for (const auto& s : ValidStates(guarded, 20, 5)) {
    const SmallMatrix J = guarded.Jacobian(s);
    for (int v = 0; v < 3; ++v) {
      GroundIkState a = s, b = s;
      const double h = 1e-6;
      if (v == 0)
        a.psi_rad += h, b.psi_rad -= h;
      else
        a.q[v - 1] += h, b.q[v - 1] -= h;
      EXPECT_NEAR((J.col(v) - (guarded.EndEffector(a) - guarded.EndEffector(b)) / (2 * h)).norm(), 0.0, 1e-7);
    }
    // The guard end sits where the free end's IK puts the free end plus the rigid offset.
    chain_.Pose(s.q, pose);
    const double link_angle =
        s.psi_rad - pose.angle_rad[static_cast<size_t>(GetParam())] + pose.angle_rad[static_cast<size_t>(ee)];
    EXPECT_NEAR((guarded.EndEffector(s) - ik_.EndEffector(s) - Rot2(link_angle) * (guard - free_end)).norm(), 0.0,
                1e-9);
  }
  const auto start = ValidStates(guarded, 1, 9)[0];
  const Eigen::Vector2d target = guarded.EndEffector(ValidStates(guarded, 2, 21)[1]);
  const GroundIkResult r = guarded.Solve(start, target);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_LT((guarded.EndEffector(r.state) - target).norm(), 1e-4);
  EXPECT_GT((ik_.EndEffector(r.state) - target).norm(), 0.05) << "the free end is elsewhere";
}

INSTANTIATE_TEST_SUITE_P(ContactOnEitherEndLink, GroundIkTest, ::testing::Values(0, 2),
                         [](const auto& info) { return info.param == 0 ? "Link1OnTheGround" : "Link3OnTheGround"; });

}  // namespace
}  // namespace delta::ik
