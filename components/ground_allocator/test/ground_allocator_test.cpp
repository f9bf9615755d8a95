#include <array>
#include <thread>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "delta/allocation/ground_problem.hpp"
#include "delta/control/allocation_frame.hpp"
#include "delta/ground_allocator/ground_allocator_component.hpp"
#include "delta/model/contact.hpp"
#include "robot_fixture.hpp"
#include "test_rig.hpp"

namespace delta::ground_allocator {
namespace {

using namespace std::chrono_literals;
using runtime::Time;

class GroundAllocatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    comp_ = &rig_.Add("ground_allocator", std::make_unique<GroundAllocatorComponent>());
    exec_ = rig_.MakeExecutor({comp_}, runtime::OutputMode::kChain, 10ms);
    desc_ = ::delta::testing::DeltaRobot();
  }
  // Standing on the frames in the standard shape, baselink at (roll, pitch), at rest.
  msg::RobotState Standing(double roll, double pitch, const Eigen::Vector3d& phi) {
    msg::RobotState s{};
    s.valid = true;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
    s.q_WB[0] = q.w();
    s.q_WB[1] = q.x();
    s.q_WB[2] = q.y();
    s.q_WB[3] = q.z();
    s.rpy_WB_rad[0] = roll;
    s.rpy_WB_rad[1] = pitch;
    s.joint_count = 2;
    s.joint_angle_rad[0] = s.joint_angle_rad[1] = desc_.standard_joint_angles_rad[0];
    s.gimbal_count = 3;
    for (int i = 0; i < 3; ++i) s.gimbal_angle_rad[i] = phi[i];
    return s;
  }
  void Target(double roll) {
    msg::PoseSetpoint sp{};
    sp.baselink_rpy_valid = true;
    sp.rpy_WB_rad[0] = roll;
    setpoint_.Write(sp);
  }
  // One tick; the command and the problem it solved, rebuilt here from the same inputs.
  struct Tick {
    msg::ActuatorCommand cmd{};
    msg::AllocatorDiagnostics diag{};
    allocation::GroundCheck check{};
  };
  Tick Run(const msg::RobotState& s, double roll_des, bool vertical, int64_t t_ms) {
    state_.Write(s);
    exec_->RunOnce(Time{t_ms * 1'000'000});
    Tick t;
    EXPECT_TRUE(cmd_.TakeLatest(t.cmd));
    EXPECT_TRUE(diag_.TakeLatest(t.diag));
    model::Kinematics k(desc_);
    const Eigen::VectorXd q = desc_.standard_joint_angles_rad;
    const Eigen::Vector3d phi(s.gimbal_angle_rad[0], s.gimbal_angle_rad[1], s.gimbal_angle_rad[2]);
    // The allocation's frame: the measured attitude (gravity-aligned), pivot side as the component picks it.
    const Eigen::Quaterniond q_WB(s.q_WB[0], s.q_WB[1], s.q_WB[2], s.q_WB[3]);
    model::ComputeKinematics(desc_, k, q, phi, control::AllocationFrame(q_WB.toRotationMatrix(), 0.0, roll_des, 0.0));
    const auto contact = model::ComputeContactPoint(desc_, k);
    const Eigen::Vector3d tau(t.diag.target_wrench[3], t.diag.target_wrench[4], t.diag.target_wrench[5]);
    const auto p =
        allocation::MakeGroundProblem(desc_, k, contact, tau, phi, allocation::GroundWeights{1.0, 0.1, 0.5}, vertical);
    t.check = allocation::CheckGroundSolution(p, Eigen::Map<const Eigen::VectorXd>(t.cmd.thrust_N, 3),
                                              Eigen::Map<const Eigen::VectorXd>(t.cmd.vectoring_rad, 3));
    return t;
  }

  testing::TestRig rig_;
  testing::RigComponent* comp_ = nullptr;
  std::unique_ptr<runtime::Executor> exec_;
  model::RobotDescription desc_;
  runtime::Writer<msg::RobotState> state_{rig_.participant(), msg::topic::kRobotState, runtime::QosClass::kStream};
  runtime::Writer<msg::PoseSetpoint> setpoint_{rig_.participant(), msg::topic::kSetpoint, runtime::QosClass::kCommand};
  runtime::Reader<msg::AllocatorDiagnostics> diag_{rig_.participant(), msg::topic::kGroundDiagnostics,
                                                   runtime::QosClass::kStream};
  runtime::Reader<msg::ActuatorCommand> cmd_{rig_.participant(), msg::topic::kGroundCommand,
                                             runtime::QosClass::kStream};
};

// Standing vertically on target: the moment is met, the contact force stays in the friction
// pyramid (the controller's mu) with no lift-off, the rotors face outward (VERTICAL_STATE).
TEST_F(GroundAllocatorTest, StandingVerticalIsHeldInsideTheFrictionPyramid) {
  Target(M_PI / 2);
  const Tick t = Run(Standing(M_PI / 2, 0.0, Eigen::Vector3d::Constant(M_PI / 2)), M_PI / 2, true, 10);
  EXPECT_TRUE(t.cmd.solver_ok) << t.diag.stage_reason;
  EXPECT_EQ(t.cmd.allocator, delta_msg_ALLOC_GROUND);
  EXPECT_STREQ(std::string(t.diag.stage_reason).substr(0, 10).c_str(), "[VERTICAL]");
  EXPECT_LT(t.check.moment_residual, 1e-6);
  EXPECT_LE(t.check.max_violation, 1e-6);
  EXPECT_LE(t.check.friction_ratio, desc_.friction_mu + 1e-6);
  std::printf("standing vertical: thrust [%.2f %.2f %.2f] N, phi [%.3f %.3f %.3f] rad, friction ratio %.3f, stage %s\n",
              t.cmd.thrust_N[0], t.cmd.thrust_N[1], t.cmd.thrust_N[2], t.cmd.vectoring_rad[0], t.cmd.vectoring_rad[1],
              t.cmd.vectoring_rad[2], t.check.friction_ratio, t.diag.stage_reason);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(t.cmd.thrust_N[i], 0.0);
    EXPECT_LE(t.cmd.thrust_N[i], 26.5);
    EXPECT_GT(t.cmd.vectoring_rad[i], 0.0) << "outward-facing rotors in VERTICAL_STATE";
    EXPECT_LT(t.cmd.vectoring_rad[i], M_PI);
  }
}

// Over a sweep of baselink attitudes around the vertical (attitude errors up to 0.3 rad in roll
// and 0.2 rad in pitch), every accepted output satisfies the friction pyramid and no lift-off;
// a failed solve is flagged (solver_ok false), never passed off as good.
TEST_F(GroundAllocatorTest, EveryAcceptedOutputRespectsFrictionAndLiftOffOverASweep) {
  Target(M_PI / 2);
  int t_ms = 10, accepted = 0, total = 0;
  for (double roll = M_PI / 2 - 0.3; roll <= M_PI / 2 + 0.3 + 1e-9; roll += 0.1) {
    for (double pitch = -0.2; pitch <= 0.2 + 1e-9; pitch += 0.1) {
      const bool vertical = std::abs(M_PI / 2 - std::abs(roll)) < 0.2;
      const Tick t = Run(Standing(roll, pitch, Eigen::Vector3d::Constant(M_PI / 2)), M_PI / 2, vertical, t_ms += 10);
      ++total;
      for (int i = 0; i < 3; ++i)
        ASSERT_TRUE(std::isfinite(t.cmd.thrust_N[i]) && std::isfinite(t.cmd.vectoring_rad[i]));
      if (!t.cmd.solver_ok) continue;
      ++accepted;
      EXPECT_LE(t.check.friction_ratio, desc_.friction_mu + 1e-6) << "roll " << roll << " pitch " << pitch;
      EXPECT_LE(t.check.max_violation, 1e-6) << "roll " << roll << " pitch " << pitch;
      EXPECT_LT(t.check.moment_residual, 1e-6) << "roll " << roll << " pitch " << pitch;
    }
  }
  EXPECT_GE(accepted, total * 8 / 10) << accepted << " of " << total << " attitudes allocated";
  std::printf("%d of %d attitudes allocated\n", accepted, total);
}

// The diagnostics carry the angular acceleration the attitude controller asked for (the paper's
// door figure plots its yaw component), the one the reported torque was made from: standing on
// the roll target at rest with the yaw target 0.2 rad to either side, it turns towards the
// target, the torque follows it with one positive inertia, and the roll and pitch stay at rest.
TEST_F(GroundAllocatorTest, TheDiagnosticsCarryTheCommandedAngularAcceleration) {
  std::array<double, 2> alpha_z{}, ratio{};
  for (int side = 0; side < 2; ++side) {
    msg::PoseSetpoint sp{};
    sp.baselink_rpy_valid = true;
    sp.rpy_WB_rad[0] = M_PI / 2;
    sp.rpy_WB_rad[2] = side == 0 ? 0.2 : -0.2;
    setpoint_.Write(sp);
    const Tick t = Run(Standing(M_PI / 2, 0.0, Eigen::Vector3d::Constant(M_PI / 2)), M_PI / 2, true, 10 + 10 * side);
    alpha_z[side] = t.diag.target_alpha_C[2];
    ratio[side] = t.diag.target_wrench[5] / t.diag.target_alpha_C[2];
    EXPECT_NEAR(t.diag.target_alpha_C[0], 0.0, 1e-6);
    EXPECT_NEAR(t.diag.target_alpha_C[1], 0.0, 1e-6);
  }
  EXPECT_GT(alpha_z[0], 0.1) << "towards the yaw target";
  // (Less the first tick's integral, which the second unwinds.)
  EXPECT_NEAR(alpha_z[1], -alpha_z[0], 0.05 * alpha_z[0]) << "the same error the other way";
  EXPECT_GT(ratio[0], 0.0) << "the torque turns the same way";
  EXPECT_NEAR(ratio[1], ratio[0], 1e-6 * ratio[0]) << "one inertia for both";
}

TEST_F(GroundAllocatorTest, InvalidStateGivesTheSafeZeroThrustCommand) {
  auto s = Standing(M_PI / 2, 0.0, Eigen::Vector3d::Constant(M_PI / 2));
  s.valid = false;
  std::snprintf(s.health_reason, sizeof s.health_reason, "mocap timeout");
  state_.Write(s);
  exec_->RunOnce(Time{10'000'000});
  msg::ActuatorCommand c{};
  ASSERT_TRUE(cmd_.TakeLatest(c));
  EXPECT_FALSE(c.solver_ok);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(c.thrust_N[i], 0.0);
  EXPECT_EQ(comp_->health.Get().state, delta_msg_COMP_ERROR);
  EXPECT_NE(comp_->health.Get().message.find("mocap timeout"), std::string::npos) << comp_->health.Get().message;
}

// In flight (a current flight setpoint) the allocator idles: no command, the diagnostics say why.
// Once the setpoint stops (landed) it allocates again within the setpoint's 50 ms.
TEST_F(GroundAllocatorTest, ItIdlesWhileAFlightSetpointIsCurrentAndAllocatesAgainAfterIt) {
  const msg::RobotState pose = Standing(M_PI / 2, 0.0, Eigen::Vector3d::Constant(M_PI / 2));  // any pose
  msg::PoseSetpoint flight{};
  flight.position_valid = true;
  flight.p_WC_m[2] = 1.0;
  int64_t t_ms = 0;
  for (int k = 0; k < 20; ++k) {
    setpoint_.Write(flight);
    state_.Write(pose);
    exec_->RunOnce(Time{(t_ms += 10) * 1'000'000});
  }
  msg::ActuatorCommand c{};
  EXPECT_FALSE(cmd_.TakeLatest(c)) << "no ground command in flight";
  msg::AllocatorDiagnostics d{};
  ASSERT_TRUE(diag_.TakeLatest(d));
  EXPECT_EQ(d.stage, delta_msg_STAGE_NONE);
  EXPECT_STREQ(d.stage_reason, "idle: the flight allocator has the robot (flight setpoint)");
  EXPECT_EQ(d.solve_time_us, 0.0);
  int ticks_to_command = 0;
  for (int k = 1; k <= 20 && ticks_to_command == 0; ++k) {
    state_.Write(pose);
    exec_->RunOnce(Time{(t_ms += 10) * 1'000'000});
    if (cmd_.TakeLatest(c)) ticks_to_command = k;
  }
  ASSERT_GT(ticks_to_command, 0) << "no ground command within 200 ms of the last flight setpoint";
  EXPECT_LE(ticks_to_command, 6);
  EXPECT_EQ(c.allocator, delta_msg_ALLOC_GROUND);
  EXPECT_NE(c.stage, delta_msg_STAGE_NONE);
}

// MANIPULATION with door_open's integral gains: the yaw reference 0.3 rad ahead of a robot that
// does not turn (blocked) builds the yaw integral's push; then the robot yaws at 1.5 rad/s the way
// it pushes (the load it pushed against gave way). Returns the demanded yaw torque at the first
// and the 30th tick of that spin.
class ManipulationSpinTest : public GroundAllocatorTest {
 public:
  std::pair<double, double> SpinAfterAPush(double spin_unwind_radps) {
    comp_->record.params.Set("gains.manipulation.attitude.i", std::vector<double>{6.0, 0.0, 6.0});
    comp_->record.params.Set("manipulation.spin_unwind_radps", spin_unwind_radps);
    comp_->record.component->OnParameterChanged("gains.manipulation.attitude.i");
    msg::PoseSetpoint sp{};
    sp.baselink_rpy_valid = true;
    sp.manipulating = true;
    sp.rpy_WB_rad[0] = M_PI / 2;
    sp.rpy_WB_rad[2] = 0.3;
    msg::RobotState s = Standing(M_PI / 2, 0.0, Eigen::Vector3d::Constant(M_PI / 2));
    int64_t t_ms = 0;
    auto tick = [&] {
      setpoint_.Write(sp);  // the supervisor's stream (a setpoint is valid for 1 s)
      return Run(s, M_PI / 2, true, t_ms += 10).diag.target_wrench[5];
    };
    for (int k = 0; k < 400; ++k) tick();  // 4 s: the integral pushes 6 x 0.3 x 4 = 7.2 rad/s^2
    s.w_WC_C_radps[2] = 1.5;
    const double first = tick();
    double last = first;
    for (int k = 1; k < 30; ++k) last = tick();
    return {first, last};
  }
};

TEST_F(ManipulationSpinTest, TheYawIntegralIsBledOffWhenTheRobotSpinsTheWayItPushes) {
  const auto [first, last] = SpinAfterAPush(0.8);
  EXPECT_GT(first, 0.0);
  // 0.9 per tick over 29 ticks leaves 5 % of the integral's push (about 0.8 Nm here).
  EXPECT_LT(last, first - 0.5) << "first " << first << " Nm, after 0.3 s " << last << " Nm";
}

TEST_F(ManipulationSpinTest, WithoutTheRuleTheIntegralKeepsItsPush) {
  const auto [first, last] = SpinAfterAPush(0.0);
  EXPECT_GE(last, first - 1e-6) << "first " << first << " Nm, after 0.3 s " << last << " Nm";
}

// Standing in MANIPULATION with the roll reference 1 rad and the yaw reference 3 rad away: the attitude law asks for
// more yaw torque than the thrusts and the cone allow, the chain meets part of it (its reason says how much, and the
// command counts as good), and meanwhile the integral holds still instead of winding up against the limits: with the
// error held, the commanded acceleration stays where it is.
TEST_F(GroundAllocatorTest, AnUnreachableTorqueIsEasedAndTheIntegralHoldsMeanwhile) {
  comp_->record.params.Set("gains.manipulation.attitude.i", std::vector<double>{6.0, 0.0, 6.0});
  comp_->record.params.Set("gains.attitude.p", std::vector<double>{1000.0, 6.0, 8.0});
  comp_->record.component->OnParameterChanged("gains.attitude.p");
  msg::PoseSetpoint sp{};
  sp.baselink_rpy_valid = true;
  sp.manipulating = true;
  sp.rpy_WB_rad[0] = M_PI / 2 + 0.1;
  sp.rpy_WB_rad[2] = 0.3;
  const msg::RobotState s = Standing(M_PI / 2, 0.0, Eigen::Vector3d::Constant(M_PI / 2));
  int64_t t_ms = 0;
  auto tick = [&] {
    setpoint_.Write(sp);
    std::this_thread::sleep_for(1ms);  // the setpoint's delivery over DDS
    return Run(s, M_PI / 2, true, t_ms += 10);
  };
  auto eased = [](const Tick& t) {
    return std::string(t.diag.stage_reason).find("torque eased to") != std::string::npos;
  };
  Tick t = tick();
  for (int k = 0; k < 400 && !eased(t); ++k) t = tick();
  ASSERT_TRUE(eased(t)) << t.diag.stage_reason << " alpha " << t.diag.target_alpha_C[0] << " "
                        << t.diag.target_alpha_C[1] << " " << t.diag.target_alpha_C[2] << " torque "
                        << t.diag.target_wrench[3] << " " << t.diag.target_wrench[4] << " " << t.diag.target_wrench[5];
  EXPECT_TRUE(t.cmd.solver_ok) << t.diag.stage_reason;
  EXPECT_EQ(t.cmd.stage, delta_msg_STAGE_EASED);
  EXPECT_EQ(t.diag.stage, delta_msg_STAGE_EASED);
  const double alpha = t.diag.target_alpha_C[2];
  const Tick next = tick();
  ASSERT_TRUE(eased(next)) << next.diag.stage_reason;
  EXPECT_DOUBLE_EQ(next.diag.target_alpha_C[2], alpha) << "the yaw integral wound on while eased";
}

}  // namespace
}  // namespace delta::ground_allocator
