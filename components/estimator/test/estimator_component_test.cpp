#include "delta/estimator/estimator_component.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot_fixture.hpp"
#include "test_rig.hpp"

namespace delta::estimator {
namespace {

using namespace std::chrono_literals;
using runtime::Time;

TEST(EstimatorComponentTest, PublishesTheCogStateAndTurnsUnhealthyWithoutMocap) {
  testing::TestRig rig;
  auto& comp = rig.Add("estimator", std::make_unique<EstimatorComponent>());
  auto exec = rig.MakeExecutor({&comp}, runtime::OutputMode::kChain, 5ms);
  runtime::Writer<msg::ImuSample> imu(rig.participant(), msg::topic::kImu, runtime::QosClass::kStream);
  runtime::Writer<msg::MocapPose> mocap(rig.participant(), msg::topic::kMocapPose, runtime::QosClass::kStream);
  runtime::Reader<msg::RobotState> out(rig.participant(), msg::topic::kRobotState, runtime::QosClass::kStream);
  msg::RobotState st{};
  for (int k = 1; k <= 100; ++k) {
    const int64_t t = k * 5'000'000;
    msg::ImuSample s{};
    s.header.sample_stamp_ns = t;
    s.acc_mps2[2] = 9.80665;
    imu.Write(s);
    if (k % 2 == 0) {
      msg::MocapPose m{};
      m.p_WB_m[0] = 1.0;
      m.p_WB_m[2] = 0.8;
      m.q_WB[0] = 1.0;
      m.tracking_valid = true;
      mocap.Write(m);
    }
    exec->RunOnce(Time{t});
  }
  ASSERT_TRUE(out.TakeLatest(st));
  EXPECT_TRUE(st.valid) << st.health_reason;
  EXPECT_EQ(st.health, delta_msg_EST_OK);
  // CoG = baselink origin + its offset in the standard shape (the model's p_BCo_B).
  const auto& desc = ::delta::testing::DeltaRobot();
  model::Kinematics k(desc);
  ComputeKinematics(desc, k, desc.standard_joint_angles_rad, Eigen::VectorXd::Zero(3));
  EXPECT_NEAR(st.p_WC_m[0], 1.0 + k.p_BCo_B.x(), 1e-3);
  EXPECT_NEAR(st.p_WC_m[2], 0.8 + k.p_BCo_B.z(), 1e-3);
  EXPECT_TRUE(st.contact_valid);
  // IMU goes on, mocap stops: unhealthy after 0.5 s, with the reason.
  for (int k2 = 101; k2 <= 220; ++k2) {
    msg::ImuSample s{};
    s.header.sample_stamp_ns = k2 * 5'000'000LL;
    s.acc_mps2[2] = 9.80665;
    imu.Write(s);
    exec->RunOnce(Time{k2 * 5'000'000LL});
  }
  ASSERT_TRUE(out.TakeLatest(st));
  EXPECT_FALSE(st.valid);
  EXPECT_EQ(st.health, delta_msg_EST_UNHEALTHY);
  EXPECT_STREQ(st.health_reason, "mocap timeout");
}

// A mocap jump shows up as an innovation of that size on delta/estimator/diagnostics (one
// sample per correction), and shrinks as the filter converges.
TEST(EstimatorComponentTest, PublishesInnovationsPerMocapCorrection) {
  testing::TestRig rig;
  auto& comp = rig.Add("estimator", std::make_unique<EstimatorComponent>());
  auto exec = rig.MakeExecutor({&comp}, runtime::OutputMode::kChain, 5ms);
  runtime::Writer<msg::ImuSample> imu(rig.participant(), msg::topic::kImu, runtime::QosClass::kStream);
  runtime::Writer<msg::MocapPose> mocap(rig.participant(), msg::topic::kMocapPose, runtime::QosClass::kStream);
  runtime::Reader<msg::EstimatorDiagnostics> diag(rig.participant(), msg::topic::kEstimatorDiagnostics,
                                                  runtime::QosClass::kStream, {256});
  std::vector<runtime::Received<msg::EstimatorDiagnostics>> got;
  auto step = [&](int k, double x) {
    msg::ImuSample s{};
    s.header.sample_stamp_ns = k * 5'000'000LL;
    s.acc_mps2[2] = 9.80665;
    imu.Write(s);
    if (k % 2 == 0) {
      msg::MocapPose m{};
      m.p_WB_m[0] = x;
      m.q_WB[0] = 1.0;
      m.tracking_valid = true;
      mocap.Write(m);
    }
    exec->RunOnce(Time{k * 5'000'000LL});
    diag.Take(got, 256);
  };
  for (int k = 1; k <= 200; ++k) step(k, 0.0);
  const size_t before = got.size();
  EXPECT_EQ(before, 100u) << "one diagnostics sample per mocap sample";
  EXPECT_LT(std::abs(got.back().value.position_innovation_m[0]), 1e-6) << "converged on a still robot";
  step(201, 0.0);
  step(202, 0.1);  // the robot "jumps" 10 cm
  ASSERT_GT(got.size(), before);
  EXPECT_NEAR(got.back().value.position_innovation_m[0], 0.1, 0.01);
  EXPECT_EQ(got.back().value.mocap_samples, 101u);
  for (int k = 203; k <= 300; ++k) step(k, 0.1);
  EXPECT_LT(std::abs(got.back().value.position_innovation_m[0]), 0.01) << "the filter caught up";
}

}  // namespace
}  // namespace delta::estimator
