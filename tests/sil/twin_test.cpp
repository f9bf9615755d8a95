// The MuJoCo twin generated from the robot description, against the model library and physics.
#include "twin/twin.hpp"

#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "delta/model/kinematics.hpp"
#include "robot_fixture.hpp"
#include "test_domain.hpp"

namespace delta::sim {
namespace {

TEST(TwinTest, KinematicsAgreeWithTheModelLibraryForRandomShapes) {
  const auto& d = ::delta::testing::DeltaRobot();
  Twin twin(d);
  model::Kinematics k(d);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> Q(0.0, 2.09), P(-M_PI, M_PI);
  for (int t = 0; t < 50; ++t) {
    const std::vector<double> q = {Q(rng), Q(rng)}, phi = {P(rng), P(rng), P(rng)};
    twin.SetShape(q, phi);
    ComputeKinematics(d, k, Eigen::Map<const Eigen::VectorXd>(q.data(), 2),
                      Eigen::Map<const Eigen::VectorXd>(phi.data(), 3));
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d p_model =
          k.X_BL[static_cast<size_t>(i)] * Eigen::Vector3d(d.links[static_cast<size_t>(i)].rotor.x_m, 0, 0);
      EXPECT_LT((twin.SiteInBase(RotorSiteName(i)) - p_model).norm(), 1e-9) << "shape " << t << " rotor " << i;
      // Thrust axis: the site's z axis in the baselink frame against R_BL u(phi).
      const int sid = mj_name2id(twin.model(), mjOBJ_SITE, RotorSiteName(i).c_str());
      const Eigen::Matrix3d R_site =
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(twin.data()->site_xmat + 9 * sid);
      const Eigen::Vector3d u_twin = twin.BaseRotation().transpose() * R_site.col(2);
      const Eigen::Vector3d u_model =
          k.X_BL[static_cast<size_t>(i)].linear() *
          model::RotorDirectionInLink(d.links[static_cast<size_t>(i)].rotor.tilt_rad, phi[static_cast<size_t>(i)]);
      EXPECT_LT((u_twin - u_model).norm(), 1e-9);
    }
  }
}

TEST(TwinTest, FreeFallMatchesGravity) {
  MjcfOptions o;
  o.initial_height_m = 5.0;
  Twin twin(::delta::testing::DeltaRobot(), o);
  const double z0 = twin.BasePosition().z();
  for (int i = 0; i < 500; ++i) twin.Step();
  const double t = twin.time();
  EXPECT_NEAR(t, 0.5, 1e-9);
  EXPECT_NEAR(z0 - twin.BasePosition().z(), 0.5 * 9.80665 * t * t, 0.005 * 0.5 * 9.80665 * t * t);
}

TEST(TwinTest, SameSeedGivesBitIdenticalRuns) {
  auto run = [](unsigned seed) {
    Twin twin(::delta::testing::DeltaRobot(), {}, {}, seed);
    twin.SetThrustCommand({14.0, 14.5, 13.5});
    for (int i = 0; i < 1500; ++i) twin.Step();
    return twin.StateVector();
  };
  const auto a = run(3), b = run(3), c = run(4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c) << "the seed drives the thrust noise";
}

TEST(TwinTest, StandardShapeStandsOnItsFramesAndRollsWithoutSlip) {
  const auto& d = ::delta::testing::DeltaRobot();
  // A 4 cm wide rim, so that the wheel stands without control (the default thin rim does not).
  MjcfOptions o;
  o.arc_width_m = 0.04;
  Twin twin(d, o);
  // Stand the wheel up: the link plane vertical, the wheel centre 0.405 m above the ground.
  mjData* data = twin.data();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d centre_B(d.links[1].arc.center_m.x(), d.links[1].arc.center_m.y(), 0.0);
  const Eigen::Vector3d base = Eigen::Vector3d(0, 0, 0.406) - q * centre_B;
  for (int k = 0; k < 3; ++k) data->qpos[k] = base[k];
  data->qpos[3] = q.w();
  data->qpos[4] = q.x();
  data->qpos[5] = q.y();
  data->qpos[6] = q.z();
  mj_forward(twin.model(), data);
  for (int i = 0; i < 1000; ++i) twin.Step();
  const Eigen::Vector3d axis_W = twin.BaseRotation() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::abs(axis_W.z()), 0.1) << "still standing on its frames after 1 s";
  // Roll: a torque about the wheel axis on the baselink for 2 s.
  const int base_body = mj_name2id(twin.model(), mjOBJ_BODY, LinkBodyName(d.baselink).c_str());
  const Eigen::Vector3d start = twin.BasePosition() + twin.BaseRotation() * centre_B;
  double angle = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d a = twin.BaseRotation() * Eigen::Vector3d::UnitZ();
    for (int k = 0; k < 3; ++k) data->xfrc_applied[6 * base_body + 3 + k] = 3.0 * a[k];
    const Eigen::Vector3d w(data->qvel[3], data->qvel[4], data->qvel[5]);  // body-frame angular velocity
    angle += w.z() * twin.model()->opt.timestep;
    twin.Step();
  }
  const Eigen::Vector3d end = twin.BasePosition() + twin.BaseRotation() * centre_B;
  const double travel = (end - start).head<2>().norm();
  const double rolled = std::abs(angle) * d.links[0].arc.radius_m;
  ASSERT_GT(rolled, 1.0) << "it rolled";
  const double slip = std::abs(1.0 - travel / rolled);
  RecordProperty("slip_ratio", std::to_string(slip));
  std::printf("rolled %.3f m of arc, travelled %.3f m, slip %.4f\n", rolled, travel, slip);
  EXPECT_LT(slip, 0.02) << "travel " << travel << " m for " << rolled << " m of arc";
}

}  // namespace
}  // namespace delta::sim

namespace delta::sim {
namespace {

TEST(TwinTest, ScenarioObjectsJoinTheGeneratedModel) {
  MjcfOptions o;
  o.extra_worldbody_xml =
      "    <body name=\"box\" pos=\"1 0 0.1\"><freejoint/><geom type=\"box\" size=\"0.1 0.1 0.1\" "
      "mass=\"0.5\"/></body>\n";
  Twin twin(::delta::testing::DeltaRobot(), o);
  EXPECT_GE(mj_name2id(twin.model(), mjOBJ_BODY, "box"), 0);
}

TEST(TwinTest, AnImpulseDisturbanceMovesTheRobotByItsMomentum) {
  MjcfOptions o;
  o.initial_height_m = 50.0;  // in the air: no contact, so momentum is exact
  Twin twin(::delta::testing::DeltaRobot(), o);
  twin.AddDisturbance(::delta::testing::DeltaRobot().baselink, 0.1, 0.1, Eigen::Vector3d(36.5, 0, 0),
                      Eigen::Vector3d::Zero());
  for (int i = 0; i < 300; ++i) twin.Step();
  // 36.5 N for 0.1 s on 3.65 kg: 1 m/s along x (linear momentum of the whole free body).
  const int root = mj_name2id(twin.model(), mjOBJ_BODY, LinkBodyName(::delta::testing::DeltaRobot().baselink).c_str());
  mj_subtreeVel(twin.model(), twin.data());
  EXPECT_NEAR(twin.data()->subtree_linvel[3 * root], 1.0, 0.01);
}

// Two pushes on the same body at different times both act (the later one's idle time must not
// cancel the earlier one).
TEST(TwinTest, SeveralDisturbancesOnOneBodyAddUp) {
  MjcfOptions o;
  o.initial_height_m = 50.0;
  Twin twin(::delta::testing::DeltaRobot(), o);
  twin.AddDisturbance(::delta::testing::DeltaRobot().baselink, 0.1, 0.1, Eigen::Vector3d(36.5, 0, 0),
                      Eigen::Vector3d::Zero());
  twin.AddDisturbance(::delta::testing::DeltaRobot().baselink, 0.3, 0.1, Eigen::Vector3d(0, 36.5, 0),
                      Eigen::Vector3d::Zero());
  for (int i = 0; i < 500; ++i) twin.Step();
  const int root = mj_name2id(twin.model(), mjOBJ_BODY, LinkBodyName(::delta::testing::DeltaRobot().baselink).c_str());
  mj_subtreeVel(twin.model(), twin.data());
  EXPECT_NEAR(twin.data()->subtree_linvel[3 * root], 1.0, 0.01);
  EXPECT_NEAR(twin.data()->subtree_linvel[3 * root + 1], 1.0, 0.01);
}

}  // namespace
}  // namespace delta::sim
