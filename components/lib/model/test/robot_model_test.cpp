#include <filesystem>
#include <fstream>
#include <random>

#include <Eigen/Eigenvalues>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "delta/core/error.hpp"
#include "delta/model/contact.hpp"
#include "delta/model/end_effector.hpp"
#include "delta/model/joint_torque.hpp"
#include "delta/model/wrench_map.hpp"
#include "robot_fixture.hpp"
#include "test_domain.hpp"

namespace delta::model {
namespace {

using ::testing::HasSubstr;

Eigen::VectorXd Standard() { return ::delta::testing::DeltaRobot().standard_joint_angles_rad; }

std::string LoadError(const std::string& from, const std::string& to) {
  std::ifstream in(testing::SourceDir() + "/config/robot_delta.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  text.replace(pos, from.size(), to);
  const auto p = (std::filesystem::temp_directory_path() / ("robot_" + std::to_string(getpid()) + ".yaml")).string();
  std::ofstream(p) << text;
  try {
    LoadRobotDescription(p);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotDescriptionTest, LoadsThePaperRobot) {
  const auto& d = ::delta::testing::DeltaRobot();
  EXPECT_EQ(d.link_count(), 3);
  EXPECT_EQ(d.baselink, 1);
  Kinematics k(d);
  ComputeKinematics(d, k, Standard(), Eigen::VectorXd::Zero(3));
  EXPECT_NEAR(k.mass_kg, 3.65, 1e-9);
}

TEST(RobotDescriptionTest, ErrorsNameTheKey) {
  EXPECT_THAT(LoadError("max_thrust_N: 26.5, drag_ratio_m: -0.0156}\n      arc: {center_m: [0.23025",
                        "drag_ratio_m: -0.0156}\n      arc: {center_m: [0.23025"),
              HasSubstr("missing key 'robot.links[0].rotor.max_thrust_N'"));
  EXPECT_THAT(LoadError("mass_kg: 0.68898892", "mass_kg: -0.68898892"),
              HasSubstr("robot.links[2].body.mass_kg: must be > 0"));
  EXPECT_THAT(LoadError("0.00346166, 0.02400775", "-0.00346166, 0.02400775"),
              HasSubstr("robot.links[2].body.inertia_kgm2: inertia is not positive definite"));
  EXPECT_THAT(LoadError("spin: -1", "spin: 2"), HasSubstr("robot.links[1].rotor.spin: must be +1 or -1"));
  EXPECT_THAT(LoadError("total_mass_kg: 3.65", "total_mass_kg: 3.5"), HasSubstr("robot.total_mass_kg: 3.5"));
  EXPECT_THAT(LoadError("center_m: [0.23025, 0.15228]", "center_m: [0.25025, 0.15228]"),
              HasSubstr("the frames do not close into a circle"));
  EXPECT_THAT(LoadError("magnet:\n    link: 1", "magnet:\n    link: 2"),
              HasSubstr("robot.magnet.link: the magnet sits on an end link's end effector (1 or 3), got 2"));
}

// The magnet's point is link 1's end effector (the guard arc's far end): 12 cm beyond its free end
// along the link and 5 cm to the outside, as the IK's end effector; in the CoG frame it moves with
// the shape.
TEST(EndEffectorTest, TheMagnetSitsAtLinkOnesGuardEnd) {
  const auto& d = ::delta::testing::DeltaRobot();
  ASSERT_EQ(d.magnet_link, 0);
  const Eigen::Vector3d e = EndEffectorL(d, 0);
  EXPECT_NEAR(e.x(), -0.12, 0.01) << "beyond the free end (x = 0 on link 1)";
  EXPECT_NEAR(std::abs(e.y()), 0.05, 0.01);
  Kinematics k(d);
  ComputeKinematics(d, k, Standard(), Eigen::VectorXd::Zero(3));
  const Eigen::Vector3d m = MagnetPointC(d, k);
  EXPECT_NEAR((m - (k.R_CL[0] * e + k.p_CL_C[0])).norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.norm(), d.links[0].arc.radius_m, 0.02) << "on the guard circle in the standard shape";
}

TEST(KinematicsTest, StandardShapeClosesTheFramesIntoOneCircle) {
  const auto& d = ::delta::testing::DeltaRobot();
  Kinematics k(d);
  ComputeKinematics(d, k, Standard(), Eigen::VectorXd::Zero(3));
  // Every arc's centre coincides; each arc's points lie 0.405 m from it.
  const Eigen::Vector3d c0 = ArcPoint(d, k, 0, M_PI / 2) + k.R_CL[0] * Eigen::Vector3d(0, d.links[0].arc.radius_m, 0);
  for (int i = 0; i < 3; ++i) {
    for (double a : {0.5236, 1.2, 2.0, 2.618})
      EXPECT_NEAR((ArcPoint(d, k, i, a) - c0).norm(), 0.405, 2e-4) << i << " " << a;
  }
  // Rotors on a circle of 0.164 m around the wheel centre, 120 deg apart (hand-derived:
  // sqrt(0.06025^2 + 0.15228^2) = 0.16377 m).
  for (int i = 0; i < 3; ++i) EXPECT_NEAR((k.p_CRotor_C[static_cast<size_t>(i)] - c0).norm(), 0.16377, 2e-4);
  const Eigen::Vector3d a = k.p_CRotor_C[0] - c0, b = k.p_CRotor_C[1] - c0;
  EXPECT_NEAR(std::acos(a.dot(b) / a.norm() / b.norm()), 2.0 * M_PI / 3.0, 1e-3);
}

TEST(KinematicsTest, MassIsInvariantAndCogFrameOnlyRotatesInertia) {
  const auto& d = ::delta::testing::DeltaRobot();
  Kinematics k0(d), k1(d), k2(d);
  ComputeKinematics(d, k0, Standard(), Eigen::VectorXd::Zero(3));
  ComputeKinematics(d, k1, Eigen::Vector2d(0.0, 2.0943951), Eigen::VectorXd::Zero(3));
  ComputeKinematics(d, k2, Standard(), Eigen::VectorXd::Zero(3), M_PI / 2, 0.3);
  EXPECT_NEAR(k0.mass_kg, k1.mass_kg, 1e-12);
  EXPECT_GT((k0.p_BCo_B - k1.p_BCo_B).norm(), 0.05) << "the CoG moves when the shape changes";
  EXPECT_NEAR((k0.p_BCo_B - k2.p_BCo_B).norm(), 0.0, 1e-12) << "the CoG frame's attitude does not move the CoG";
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e0(k0.I_C), e2(k2.I_C);
  EXPECT_LT((e0.eigenvalues() - e2.eigenvalues()).norm(), 1e-12);
  EXPECT_GT((k0.I_C - k2.I_C).norm(), 1e-3);
  EXPECT_LT((k2.I_C - k2.R_CB * k0.I_C * k2.R_CB.transpose()).norm(), 1e-12);
}

TEST(WrenchMapTest, SymmetricHoverColumnsMatchHandDerivedValues) {
  // Zero tilt, zero vectoring, standard shape: every thrust is along +z of {C} and its moment is
  // p_i x e_z + sigma_i e_z.
  RobotDescription d = ::delta::testing::DeltaRobot();
  for (auto& l : d.links) l.rotor.tilt_rad = 0.0;
  Kinematics k(d);
  ComputeKinematics(d, k, Standard(), Eigen::VectorXd::Zero(3));
  WrenchMap Q;
  ComputeWrenchMap(d, k, Q);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d p = k.p_CRotor_C[static_cast<size_t>(i)];
    EXPECT_LT((Q.col(i).head<3>() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
    EXPECT_NEAR(Q(3, i), p.y(), 1e-12);
    EXPECT_NEAR(Q(4, i), -p.x(), 1e-12);
    EXPECT_NEAR(Q(5, i), d.links[static_cast<size_t>(i)].rotor.sigma(), 1e-12);
  }
}

class DerivativeTest : public ::testing::Test {
 protected:
  std::mt19937 rng_{12345};
  Eigen::VectorXd Random(int n, double lo, double hi) {
    std::uniform_real_distribution<double> u(lo, hi);
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = u(rng_);
    return v;
  }
};

TEST_F(DerivativeTest, WrenchMapDerivativeMatchesFiniteDifferences) {
  const auto& d = ::delta::testing::DeltaRobot();
  Kinematics k(d), kp(d), km(d);
  WrenchMap Q, dQ, Qp, Qm;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = Random(2, 0.0, 2.09), phi = Random(3, -M_PI, M_PI);
    const double roll = Random(1, -1.6, 1.6)[0], pitch = Random(1, -0.5, 0.5)[0];
    ComputeKinematics(d, k, q, phi, roll, pitch);
    ComputeWrenchMapDerivative(d, k, dQ);
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-6;
      Eigen::VectorXd pp = phi, pm = phi;
      pp[i] += h;
      pm[i] -= h;
      ComputeKinematics(d, kp, q, pp, roll, pitch);
      ComputeKinematics(d, km, q, pm, roll, pitch);
      // The derivative is taken at a fixed CoG (see wrench_map.hpp): undo the gimbal's CoG shift.
      for (auto* kk : {&kp, &km}) {
        for (auto& p : kk->p_CRotor_C) p += kk->R_CB * (kk->p_BCo_B - k.p_BCo_B);
      }
      ComputeWrenchMap(d, kp, Qp);
      ComputeWrenchMap(d, km, Qm);
      const Eigen::Matrix<double, 6, 1> fd = (Qp.col(i) - Qm.col(i)) / (2 * h);
      EXPECT_LT((fd - dQ.col(i)).norm(), 1e-8) << "trial " << trial << " rotor " << i;
    }
  }
}

// The gimbal's centre of mass sits off its axis, so turning a gimbal half a turn moves the CoG
// by twice that offset (perpendicular to the link axis) times the gimbal's share of the mass.
TEST_F(DerivativeTest, TurningAGimbalMovesTheCogByItsOffAxisMass) {
  const auto& d = ::delta::testing::DeltaRobot();
  Kinematics a(d), b(d);
  const Eigen::VectorXd q = d.standard_joint_angles_rad;
  Eigen::VectorXd phi = Eigen::VectorXd::Zero(3);
  ComputeKinematics(d, a, q, phi);
  phi[1] = M_PI;
  ComputeKinematics(d, b, q, phi);
  const auto& g = d.links[1].gimbal;
  const double off_axis = std::hypot(g.com_m.y(), g.com_m.z());
  EXPECT_NEAR((b.p_BCo_B - a.p_BCo_B).norm(), 2.0 * off_axis * g.mass_kg / a.mass_kg, 1e-9);
  EXPECT_NEAR(a.mass_kg, b.mass_kg, 1e-12);
}

TEST_F(DerivativeTest, GravityJointTorqueIsTheGradientOfPotentialEnergy) {
  const auto& d = ::delta::testing::DeltaRobot();
  Kinematics k(d);
  JointTorqueMap map;
  auto potential = [&](const Eigen::VectorXd& q, double roll, double pitch) {
    Kinematics kk(d);
    ComputeKinematics(d, kk, q, Eigen::VectorXd::Zero(3), roll, pitch);
    // Heights relative to the (held) baselink, along the CoG frame's vertical.
    double v = 0.0;
    for (size_t b = 0; b < kk.body_link.size(); ++b)
      v += kk.body_mass_kg[b] * d.gravity_mps2 * (kk.p_CBodyCom_C[b] + kk.R_CB * kk.p_BCo_B).z();
    return v;
  };
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = Random(2, 0.0, 2.09);
    const double roll = Random(1, -1.6, 1.6)[0], pitch = Random(1, -0.5, 0.5)[0];
    ComputeKinematics(d, k, q, Eigen::VectorXd::Zero(3), roll, pitch);
    ComputeJointTorqueMap(d, k, -1, Eigen::Vector3d::Zero(), map);
    for (int j = 0; j < 2; ++j) {
      const double h = 1e-6;
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      // With the baselink held, tau_j = dV/dq_j (the actuator holds the weight).
      EXPECT_NEAR(map.gravity_Nm[j], (potential(qp, roll, pitch) - potential(qm, roll, pitch)) / (2 * h), 1e-6)
          << trial;
    }
  }
}

TEST_F(DerivativeTest, ThrustAndContactTorquesFollowVirtualWork) {
  const auto& d = ::delta::testing::DeltaRobot();
  Kinematics k(d), kp(d), km(d);
  JointTorqueMap map;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = Random(2, 0.0, 2.09), phi = Random(3, -M_PI, M_PI);
    ComputeKinematics(d, k, q, phi, 0.3, -0.2);
    const ContactPoint c = ComputeContactPoint(d, k);
    ComputeJointTorqueMap(d, k, c.link, c.p_C, map);
    for (int j = 0; j < 2; ++j) {
      const double h = 1e-6;
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      ComputeKinematics(d, kp, qp, phi, 0.3, -0.2);
      ComputeKinematics(d, km, qm, phi, 0.3, -0.2);
      // Rotor displacement relative to the held baselink, in {C} axes.
      for (int i = 0; i < 3; ++i) {
        const size_t s = static_cast<size_t>(i);
        const Eigen::Vector3d dp =
            ((kp.p_CRotor_C[s] + kp.R_CB * kp.p_BCo_B) - (km.p_CRotor_C[s] + km.R_CB * km.p_BCo_B)) / (2 * h);
        // Angular displacement of the rotor's link: from the change of its rotation.
        const Eigen::Matrix3d dR = (kp.R_CL[s] - km.R_CL[s]) / (2 * h);
        const Eigen::Matrix3d W = dR * k.R_CL[s].transpose();
        const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
        const double sigma = d.links[s].rotor.sigma();
        const double virtual_work = dp.dot(k.u_C[s]) + w.dot(sigma * k.u_C[s]);
        EXPECT_NEAR(map.per_thrust(j, i), -virtual_work, 1e-6) << trial << " joint " << j << " rotor " << i;
      }
    }
    // d per_thrust / d phi against finite differences.
    for (int i = 0; i < 3; ++i) {
      JointTorqueMap mp, mm;
      Eigen::VectorXd pp = phi, pm = phi;
      pp[i] += 1e-6;
      pm[i] -= 1e-6;
      ComputeKinematics(d, kp, q, pp, 0.3, -0.2);
      ComputeKinematics(d, km, q, pm, 0.3, -0.2);
      ComputeJointTorqueMap(d, kp, -1, Eigen::Vector3d::Zero(), mp);
      ComputeJointTorqueMap(d, km, -1, Eigen::Vector3d::Zero(), mm);
      EXPECT_LT(((mp.per_thrust.col(i) - mm.per_thrust.col(i)) / 2e-6 - map.d_per_thrust.col(i)).norm(), 1e-7);
    }
  }
}

TEST_F(DerivativeTest, ContactPointIsTheLowestArcPointAgainstDenseSampling) {
  const auto& d = ::delta::testing::DeltaRobot();
  Kinematics k(d);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = Random(2, 0.0, 2.0944);
    const double roll = Random(1, -1.7, 1.7)[0], pitch = Random(1, -1.0, 1.0)[0];
    ComputeKinematics(d, k, q, Eigen::VectorXd::Zero(3), roll, pitch);
    const ContactPoint c = ComputeContactPoint(d, k);
    ASSERT_TRUE(c.valid);
    double sampled = 1e9;
    for (int i = 0; i < 3; ++i) {
      const auto& arc = d.links[static_cast<size_t>(i)].arc;
      for (int s = 0; s <= 20000; ++s)
        sampled = std::min(sampled, ArcPoint(d, k, i, arc.start_rad + (arc.end_rad - arc.start_rad) * s / 20000.0).z());
    }
    EXPECT_LE(c.p_C.z(), sampled + 1e-12) << "analytic must not be above any sample";
    EXPECT_NEAR(c.p_C.z(), sampled, 1e-6);
  }
}

TEST(ContactTest, StandingWheelTouchesDirectlyBelowItsCentre) {
  const auto& d = ::delta::testing::DeltaRobot();
  Kinematics k(d);
  ComputeKinematics(d, k, Standard(), Eigen::VectorXd::Zero(3), M_PI / 2, 0.4);
  const ContactPoint c = ComputeContactPoint(d, k);
  const Eigen::Vector3d centre = ArcPoint(d, k, 0, M_PI / 2) + k.R_CL[0] * Eigen::Vector3d(0, 0.405, 0);
  EXPECT_NEAR(c.p_C.x(), centre.x(), 1e-4);
  EXPECT_NEAR(c.p_C.y(), centre.y(), 1e-4);
  EXPECT_NEAR(c.p_C.z(), centre.z() - 0.405, 1e-4);
  EXPECT_FALSE(c.degenerate);
}

TEST(ChainTest, SevenLinkModuleChainClosesAndScales) {
  for (int n = 3; n <= 7; ++n) {
    const auto d = MakeChainDescription(::delta::testing::DeltaRobot(), n);
    EXPECT_EQ(d.link_count(), n);
    Kinematics k(d);
    ComputeKinematics(d, k, d.standard_joint_angles_rad, Eigen::VectorXd::Zero(n));
    WrenchMap Q;
    ComputeWrenchMap(d, k, Q);
    EXPECT_EQ(Q.cols(), n);
  }
}

TEST(StandingPitchYawTest, RecoversPitchOverTheWholeTurnAndTheHeading) {
  for (double yaw : {-2.5, -0.3, 0.0, 1.0, 3.0}) {
    for (double pitch = -3.1; pitch < 3.1; pitch += 0.37) {
      const Eigen::Vector2d py = StandingPitchYaw(RotationFromRpy(M_PI / 2, pitch, yaw));
      EXPECT_NEAR(std::remainder(py.x() - pitch, 2 * M_PI), 0.0, 1e-12) << pitch << " " << yaw;
      EXPECT_NEAR(std::remainder(py.y() - yaw, 2 * M_PI), 0.0, 1e-12) << pitch << " " << yaw;
    }
  }
}

}  // namespace
}  // namespace delta::model
