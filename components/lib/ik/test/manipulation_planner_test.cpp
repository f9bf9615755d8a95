#include "delta/ik/manipulation_planner.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot_fixture.hpp"

namespace delta::ik {
namespace {

using ::delta::testing::DeltaRobot;
using ::testing::HasSubstr;

constexpr int64_t kTickNs = 10'000'000;  // 100 Hz

// The robot standing on link 1 in the wheel shape, mid-arc, manipulation on.
RobotView StandingOnLink1() {
  const auto& d = DeltaRobot();
  const PlanarChain chain(d);
  const GroundIk ik(chain, 0, 2);
  RobotView r;
  r.valid = r.manipulation = r.standing = true;
  r.q = d.standard_joint_angles_rad;
  r.baselink_pitch_rad = ik.BaselinkPitch({0.0, r.q});
  r.contact_valid = true;
  r.contact_link = 0;
  return r;
}

class PlannerRig {
 public:
  explicit PlannerRig(RobotView robot, PlannerConfig c = {}) : planner(DeltaRobot(), c), robot(std::move(robot)) {}
  std::optional<PlannerSetpoint> Tick(const TeleopView& teleop = {}) {
    auto s = planner.Step(core::Time{now_ns}, robot, teleop);
    now_ns += tick_ns;
    return s;
  }
  ManipulationPlanner planner;
  RobotView robot;
  int64_t now_ns = 0, tick_ns = kTickNs;
};

EeRequest Position(uint32_t id, const Eigen::Vector3d& p, bool world = false) {
  EeRequest r;
  r.id = id;
  r.p = p;
  r.world_frame = world;
  return r;
}

TEST(ManipulationPlannerTest, APositionTargetIsApproachedAtTheConfiguredSpeedWithinTheServoRates) {
  PlannerRig rig(StandingOnLink1());
  ASSERT_TRUE(rig.Tick());
  const Eigen::Vector3d start = rig.planner.status().command;
  // Where the end effector is with both joints opened to 1.8 rad (a pose the IK can reach).
  const PlanarChain chain(DeltaRobot());
  const GroundIk ik(chain, 0, 2);
  const Eigen::Vector2d g = ik.EndEffector({0.0, Eigen::Vector2d(1.8, 1.8)});
  const Eigen::Vector3d goal(g.x(), 0.0, g.y());
  const double distance = (goal - start).norm();
  ASSERT_GT(distance, 0.1);
  rig.planner.Request(Position(7, goal));
  auto prev = rig.Tick();
  ASSERT_TRUE(rig.planner.status().accepted) << rig.planner.status().reason;
  EXPECT_EQ(rig.planner.status().target_id, 7u);
  Eigen::Vector3d last = rig.planner.status().command;
  int ticks = 0;
  while ((rig.planner.status().command - goal).norm() > 1e-3 && ticks < 2000) {
    const auto s = rig.Tick();
    ASSERT_TRUE(s);
    ++ticks;
    const Eigen::Vector3d c = rig.planner.status().command;
    EXPECT_LE((c - last).norm(), 0.05 * 0.01 + 2e-4) << "ee_speed_mps, to the IK tolerance (0.1 mm)";
    EXPECT_LE((s->q - prev->q).cwiseAbs().maxCoeff(), 0.1755 * 0.01 + 1e-9) << "the servos' rate";
    EXPECT_LE(s->q.maxCoeff(), 2.0944 + 1e-9);
    last = c;
    prev = s;
  }
  EXPECT_LT((rig.planner.status().command - goal).norm(), 1e-3);
  EXPECT_GE(ticks, (distance - 1e-3) / 0.05 / 0.01 - 1) << "at 0.05 m/s, to within 1 mm";
  EXPECT_LE(ticks, 3 * distance / 0.05 / 0.01) << "and not much longer than the servos need";
}

TEST(ManipulationPlannerTest, TeleopSpeedDependsOnTimeNotOnTheTickRate) {
  TeleopView full;
  full.fresh = full.deadman = true;
  full.linear = Eigen::Vector3d(0, 0, 1);  // up
  double moved[2];
  for (int k = 0; k < 2; ++k) {
    PlannerRig rig(StandingOnLink1());
    rig.tick_ns = k == 0 ? kTickNs : 2 * kTickNs;  // 100 Hz and 50 Hz
    rig.Tick();
    const double z0 = rig.planner.status().command.z();
    while (rig.now_ns <= 1'000'000'000) rig.Tick(full);
    moved[k] = rig.planner.status().command.z() - z0;
  }
  EXPECT_NEAR(moved[0], 0.05, 2e-3) << "1 s at 0.05 m/s";
  EXPECT_NEAR(moved[1], moved[0], 1e-3);
}

TEST(ManipulationPlannerTest, ReleasingTheDeadManHoldsTheTarget) {
  PlannerRig rig(StandingOnLink1());
  TeleopView stick;
  stick.fresh = stick.deadman = true;
  stick.linear = Eigen::Vector3d(1, 0, 0);
  for (int k = 0; k < 50; ++k) rig.Tick(stick);
  stick.deadman = false;
  rig.Tick(stick);
  const Eigen::Vector3d held = rig.planner.status().command;
  for (int k = 0; k < 50; ++k) rig.Tick(stick);
  EXPECT_LT((rig.planner.status().command - held).norm(), 1e-9);
}

// Pushing a door: the stick winds the heading reference at most max_yaw_lead_rad ahead of a
// blocked robot; once the door gives and the robot swings past the held reference, the
// reference stays where it was (the controller brakes the swing) instead of being dragged along.
TEST(ManipulationPlannerTest, TheHeadingLeadsABlockedRobotByTheLimitAndWaitsForOneThatSwungPast) {
  RobotView robot = StandingOnLink1();
  robot.measured_yaw_rad = 0.0;
  PlannerRig rig(robot);
  TeleopView push;
  push.fresh = push.deadman = true;
  push.yaw = 1.0;
  std::optional<PlannerSetpoint> s;
  for (int k = 0; k < 300; ++k) s = rig.Tick(push);  // 3 s at 0.3 rad/s: 0.9 rad unclamped
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->yaw_rad, 0.3, 1e-9) << "held at the lead limit ahead of the blocked robot";
  EXPECT_THAT(rig.planner.status().reason, HasSubstr("ahead of the robot"));
  push.yaw = 0.0;  // let go: the door gives, the robot swings on past the reference
  rig.robot.measured_yaw_rad = 0.9;
  for (int k = 0; k < 10; ++k) s = rig.Tick(push);
  EXPECT_NEAR(s->yaw_rad, 0.3, 1e-9) << "the reference is not dragged after the robot";
  push.yaw = -1.0;  // the stick back towards the robot: winding the lead the other way is limited
  for (int k = 0; k < 300; ++k) s = rig.Tick(push);
  EXPECT_NEAR(s->yaw_rad, 0.9 - 0.3, 1e-9);
}

TEST(ManipulationPlannerTest, BadTargetsAreRefusedWithTheReasonAndNothingMoves) {
  PlannerRig rig(StandingOnLink1());
  rig.Tick();
  const Eigen::Vector3d here = rig.planner.status().command;
  rig.planner.Request(Position(1, Eigen::Vector3d(0.3, 0, 2.5)));
  rig.Tick();
  EXPECT_FALSE(rig.planner.status().accepted);
  EXPECT_THAT(rig.planner.status().reason, HasSubstr("target refused: target (0.300, 2.500) m out of reach"));
  rig.planner.Request(Position(2, Eigen::Vector3d(std::nan(""), 0, 0.5)));
  rig.Tick();
  EXPECT_THAT(rig.planner.status().reason, HasSubstr("target refused: not finite"));
  rig.planner.Request(Position(3, here + Eigen::Vector3d(0, 0.1, 0)));
  rig.Tick();
  EXPECT_THAT(rig.planner.status().reason, HasSubstr("out of the links' plane"));
  EeRequest fast;
  fast.id = 4;
  fast.velocity = true;
  fast.v = Eigen::Vector3d(0.5, 0, 0);
  rig.planner.Request(fast);
  rig.Tick();
  EXPECT_THAT(rig.planner.status().reason, HasSubstr("velocity 0.500 m/s above the end-effector speed 0.050 m/s"));
  EXPECT_EQ(rig.planner.status().target_id, 4u);
  for (int k = 0; k < 20; ++k) rig.Tick();
  EXPECT_LT((rig.planner.status().command - here).norm(), 1e-9);
}

TEST(ManipulationPlannerTest, NoSetpointUnlessManipulatingAndRequestsThenAreRefused) {
  RobotView r = StandingOnLink1();
  r.manipulation = false;
  PlannerRig rig(r);
  rig.planner.Request(Position(9, Eigen::Vector3d(0.5, 0, 0.5)));
  EXPECT_FALSE(rig.Tick());
  EXPECT_FALSE(rig.planner.status().active);
  EXPECT_THAT(rig.planner.status().reason, HasSubstr("target refused: not manipulating"));
  rig.robot.manipulation = true;
  rig.robot.contact_link = 1;  // the baselink on the ground
  EXPECT_FALSE(rig.Tick());
  EXPECT_THAT(rig.planner.status().reason, HasSubstr("stand on an end link or hover"));
}

TEST(ManipulationPlannerTest, InFlightTheCogCarriesTheEndEffectorToAWorldTarget) {
  RobotView r;
  r.valid = r.manipulation = r.hovering = true;
  r.q = DeltaRobot().standard_joint_angles_rad;
  r.p_WC = Eigen::Vector3d(0, 0, 0.8);
  PlannerRig rig(r);
  auto s = rig.Tick();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->domain, Domain::kFlight);
  const Eigen::Vector3d offset = rig.planner.status().command - s->p_WC;
  const Eigen::Vector3d goal = rig.planner.status().command + Eigen::Vector3d(0.2, -0.1, 0.1);
  rig.planner.Request(Position(5, goal, true));
  for (int k = 0; k < 1000; ++k) s = rig.Tick();
  ASSERT_TRUE(rig.planner.status().accepted) << rig.planner.status().reason;
  EXPECT_LT((rig.planner.status().command - goal).norm(), 1e-6);
  EXPECT_LT((s->p_WC + offset - goal).norm(), 1e-6) << "yaw unchanged: the same offset";
  EXPECT_EQ(s->q, r.q) << "hover shape held";
}

}  // namespace
}  // namespace delta::ik
