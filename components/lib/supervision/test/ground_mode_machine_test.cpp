// The ground modes and their baselink references, on an injected clock and attitudes.
#include "delta/supervision/ground_mode_machine.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "delta/control/allocation_frame.hpp"

namespace delta::supervision {
namespace {

Eigen::Matrix3d Attitude(double roll, double pitch = 0.0, double yaw = 0.0) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d FromReference(const BaselinkReference& r) { return Attitude(r.rpy.x(), r.rpy.y(), r.rpy.z()); }

class GroundModeTest : public ::testing::Test {
 protected:
  // Stands up at t = 0 and follows the reference exactly for 5.5 s.
  void StandUp() {
    ASSERT_TRUE(g_.Stand(core::Time::AtSeconds(0.0), Attitude(0.0, 0.0, 0.4), &error_)) << error_;
    for (t_ = 0.0; t_ <= 5.5; t_ += 0.01) ref_ = g_.Update(core::Time::AtSeconds(t_), FromReference(ref_));
  }
  GroundModeMachine g_;
  BaselinkReference ref_;
  std::string error_;
  double t_ = 0.0;
};

TEST_F(GroundModeTest, StandUpFollowsTheProfileToTheVerticalAtTheHeldHeading) {
  ASSERT_TRUE(g_.Stand(core::Time::AtSeconds(0.0), Attitude(0.0, 0.0, 0.4), &error_));
  EXPECT_EQ(g_.mode(), delta_msg_GM_STANDING);
  const auto mid = g_.Update(core::Time::AtSeconds(2.5), Attitude(0.5));
  EXPECT_NEAR(mid.rpy.x(), M_PI / 4, 1e-9) << "min-jerk is symmetric: half way at half time";
  EXPECT_NEAR(mid.rate.x(), 1.875 * (M_PI / 2) / 5.0, 1e-9) << "peak rate 15/8 * angle / T";
  EXPECT_NEAR(mid.rpy.z(), 0.4, 1e-12);
  EXPECT_NEAR(g_.Update(core::Time::AtSeconds(6.0), Attitude(1.5)).rpy.x(), M_PI / 2, 1e-12);
  EXPECT_FALSE(g_.Stand(core::Time::AtSeconds(6.1), Attitude(M_PI / 2), &error_)) << "already standing";
}

TEST_F(GroundModeTest, RollingAdvancesPitchAndYawByTheirRatesWhileTheWheelKeepsUp) {
  EXPECT_FALSE(g_.Roll(core::Time::AtSeconds(0.0), 0.5, 0.0, Attitude(0.0), &error_));
  EXPECT_NE(error_.find("stand first"), std::string::npos) << error_;
  StandUp();
  EXPECT_FALSE(g_.Roll(core::Time::AtSeconds(t_), 1.5, 0.0, FromReference(ref_), &error_))
      << "above rolling_max_pitch_ang_vel";
  EXPECT_NE(error_.find("outside"), std::string::npos) << error_;
  ASSERT_TRUE(g_.Roll(core::Time::AtSeconds(t_), 0.6, 0.2, FromReference(ref_), &error_)) << error_;
  EXPECT_EQ(g_.mode(), delta_msg_GM_ROLLING);
  const double p0 = ref_.rpy.y(), y0 = ref_.rpy.z(), t0 = t_;
  // Two full turns: the pitch target passes the Euler singularity four times.
  for (int k = 0; k < 2100; ++k) {
    t_ += 0.01;
    ref_ = g_.Update(core::Time::AtSeconds(t_), FromReference(ref_));
  }
  EXPECT_NEAR(ref_.rpy.y() - p0, 0.6 * (t_ - t0), 1e-6);
  EXPECT_NEAR(ref_.rpy.z() - y0, 0.2 * (t_ - t0), 1e-6);
  EXPECT_NEAR(ref_.rate.y(), 0.6, 1e-12);
  EXPECT_GT(ref_.rpy.y() - p0, 4 * M_PI);
  // A wheel that stalls (0.3 rad behind) stops the targets.
  const BaselinkReference before = ref_;
  const Eigen::Matrix3d stalled =
      FromReference(before) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_GT(std::abs(GroundModeMachine::AttitudeError(stalled, before).y()), 0.2);
  ref_ = g_.Update(core::Time::AtSeconds(t_ + 0.01), stalled);
  EXPECT_DOUBLE_EQ(ref_.rpy.y(), before.rpy.y());
  EXPECT_EQ(ref_.rate.y(), 0.0);
}

TEST_F(GroundModeTest, DownTiltsThePlaneBackKeepingHeadingAndSpinThenFlyNeedsLying) {
  StandUp();
  ASSERT_TRUE(g_.Roll(core::Time::AtSeconds(t_), 0.5, 0.0, FromReference(ref_), &error_));
  for (int k = 0; k < 300; ++k) ref_ = g_.Update(core::Time::AtSeconds(t_ += 0.01), FromReference(ref_));
  EXPECT_FALSE(g_.Fly(FromReference(ref_), &error_));
  EXPECT_NE(error_.find("lie down first"), std::string::npos) << error_;
  const Eigen::Matrix3d start = FromReference(ref_);
  ASSERT_TRUE(g_.Down(core::Time::AtSeconds(t_), start, &error_)) << error_;
  const double t0 = t_;
  // Continuous start: the first reference is the standing one.
  ref_ = g_.Update(core::Time::AtSeconds(t_), start);
  EXPECT_LT((FromReference(ref_) - start).norm(), 1e-9);
  for (; t_ < t0 + 5.5; t_ += 0.01) {
    const BaselinkReference r = g_.Update(core::Time::AtSeconds(t_), FromReference(ref_));
    EXPECT_LT((FromReference(r) - FromReference(ref_)).norm(), 0.02) << "continuous at " << t_;
    ref_ = r;
  }
  const Eigen::Matrix3d lying = FromReference(ref_);
  EXPECT_NEAR(control::PlaneTilt(lying), 0.0, 1e-9);
  // The wheel's x axis keeps its heading in the plane: the lying attitude is a pure yaw.
  EXPECT_NEAR(lying(2, 2), 1.0, 1e-12);
  ASSERT_TRUE(g_.Fly(lying, &error_)) << error_;
  EXPECT_EQ(g_.mode(), delta_msg_GM_FLYING);
}

// Fallen: only once stood up. A robot still lying half-way through its stand-up has not fallen;
// standing, 0.5 rad of lean is not a fall and 0.9 rad is (fallen_rad 0.8); rolling too.
TEST_F(GroundModeTest, FallenOnlyOnceStoodUpAndBeyondItsLeanFromVertical) {
  ASSERT_TRUE(g_.Stand(core::Time::AtSeconds(0.0), Attitude(0.0), &error_)) << error_;
  g_.Update(core::Time::AtSeconds(2.5), Attitude(0.0));
  EXPECT_FALSE(g_.Fallen(Attitude(0.0))) << "lagging its stand-up is not a fall";
  g_ = GroundModeMachine{};
  StandUp();
  EXPECT_FALSE(g_.Fallen(FromReference(ref_)));
  EXPECT_FALSE(g_.Fallen(Attitude(M_PI / 2 - 0.5)));
  EXPECT_TRUE(g_.Fallen(Attitude(M_PI / 2 - 0.9)));
  EXPECT_TRUE(g_.Fallen(Attitude(M_PI / 2 + 0.9, 0.3, 1.0))) << "either side, any heading";
  ASSERT_TRUE(g_.Roll(core::Time::AtSeconds(t_), 0.3, 0.0, FromReference(ref_), &error_)) << error_;
  EXPECT_TRUE(g_.Fallen(Attitude(0.1)));
  ASSERT_TRUE(g_.Down(core::Time::AtSeconds(t_), FromReference(ref_), &error_)) << error_;
  EXPECT_FALSE(g_.Fallen(Attitude(0.1))) << "lying down is not falling";
}

TEST_F(GroundModeTest, AbortReturnsToFlyingWithTheReason) {
  StandUp();
  g_.Abort("failsafe: estimator unhealthy");
  EXPECT_EQ(g_.mode(), delta_msg_GM_FLYING);
  EXPECT_EQ(g_.reason(), "failsafe: estimator unhealthy");
}

}  // namespace
}  // namespace delta::supervision

#include "delta/supervision/command_blend.hpp"

namespace delta::supervision {
namespace {

msg::ActuatorCommand Command(delta_msg_AllocatorId id, double thrust, double phi) {
  msg::ActuatorCommand c{};
  c.allocator = id;
  c.armed = id != delta_msg_ALLOC_SUPERVISOR_SAFE;
  c.rotor_count = 3;
  for (int i = 0; i < 3; ++i) {
    c.thrust_N[i] = thrust;
    c.vectoring_rad[i] = phi;
  }
  return c;
}

TEST(CommandBlendTest, HandOverRampsFromTheLastCommandAndStoppingIsImmediate) {
  CommandBlend b(0.3);
  auto g = Command(delta_msg_ALLOC_GROUND, 4.0, 3.0);
  b.Apply(core::Time::AtSeconds(0.0), g);
  EXPECT_EQ(g.thrust_N[0], 4.0) << "no hand-over yet";
  double max_step = 0.0, previous = 4.0;
  for (double t = 0.01; t < 0.5; t += 0.01) {
    auto f = Command(delta_msg_ALLOC_FLIGHT, 12.0, -3.0);
    b.Apply(core::Time::AtSeconds(t), f);
    max_step = std::max(max_step, std::abs(f.thrust_N[0] - previous));
    previous = f.thrust_N[0];
    EXPECT_EQ(f.vectoring_rad[0], -3.0)
        << "the flight allocator's vectoring stands (it continues from the gimbals itself)";
  }
  EXPECT_EQ(previous, 12.0);
  EXPECT_LT(max_step, 8.0 * 0.01 / 0.3 + 1e-9) << "8 N over 0.3 s in 10 ms steps";
  auto safe = Command(delta_msg_ALLOC_SUPERVISOR_SAFE, 0.0, 0.0);
  safe.armed = true;
  b.Apply(core::Time::AtSeconds(0.6), safe);
  EXPECT_EQ(safe.thrust_N[0], 0.0) << "stopping is never blended";
  // From idling armed into an allocator: a ramp up, not a step.
  auto g2 = Command(delta_msg_ALLOC_GROUND, 9.0, 0.0);
  b.Apply(core::Time::AtSeconds(0.61), g2);
  EXPECT_NEAR(g2.thrust_N[0], 0.0, 1e-9);
  auto g3 = Command(delta_msg_ALLOC_GROUND, 9.0, 0.0);
  for (int k = 1; k <= 15; ++k) {
    g3 = Command(delta_msg_ALLOC_GROUND, 9.0, 0.0);
    b.Apply(core::Time::AtSeconds(0.61 + 0.01 * k), g3);
  }
  EXPECT_NEAR(g3.thrust_N[0], 4.5, 1e-9) << "half-way through the 0.3 s blend";
  // Into the ground allocator the vectoring blends too, the short way round.
  CommandBlend to_ground(0.3);
  auto f3 = Command(delta_msg_ALLOC_FLIGHT, 5.0, 3.0);
  to_ground.Apply(core::Time::AtSeconds(0.0), f3);
  for (double t = 0.01; t < 0.29; t += 0.01) {
    auto g4 = Command(delta_msg_ALLOC_GROUND, 5.0, -3.0);
    to_ground.Apply(core::Time::AtSeconds(t), g4);
    EXPECT_GT(std::abs(g4.vectoring_rad[0]), 2.9) << "3.0 -> -3.0 the short way, through pi";
  }
  // A source that brings a rotor in late (0 -> 15 N in one command) is followed at 1.5 N per
  // command, also past the end of the blend, until caught up.
  CommandBlend late(0.3);
  auto g5 = Command(delta_msg_ALLOC_GROUND, 0.0, 0.0);
  g5.armed = true;
  late.Apply(core::Time::AtSeconds(0.0), g5);
  double prev = 0.0, worst = 0.0, t = 0.01;
  for (; t < 1.0; t += 0.01) {
    auto f4 = Command(delta_msg_ALLOC_FLIGHT, t < 0.2 ? 0.0 : 15.0, 0.0);
    late.Apply(core::Time::AtSeconds(t), f4);
    worst = std::max(worst, std::abs(f4.thrust_N[0] - prev));
    prev = f4.thrust_N[0];
  }
  EXPECT_LE(worst, 1.5 + 1e-9);
  EXPECT_EQ(prev, 15.0) << "caught up";
  // Disarmed before: nothing to blend from.
  CommandBlend fresh(0.3);
  auto off = Command(delta_msg_ALLOC_SUPERVISOR_SAFE, 0.0, 0.0);
  fresh.Apply(core::Time::AtSeconds(0.0), off);
  auto f2 = Command(delta_msg_ALLOC_FLIGHT, 12.0, 0.0);
  fresh.Apply(core::Time::AtSeconds(0.01), f2);
  EXPECT_EQ(f2.thrust_N[0], 12.0);
}

// A stalled or backwards clock is reported, not hidden (the reference rule stays: a negative
// interval counts as zero, a long one is integrated).
TEST_F(GroundModeTest, AnImplausibleIntervalIsReported) {
  ASSERT_TRUE(g_.Stand(core::Time::AtSeconds(0.0), Attitude(0.0, 0.0, 0.4), &error_));
  g_.Update(core::Time::AtSeconds(0.01), Attitude(0.0));
  EXPECT_EQ(g_.interval_problem(), "");
  g_.Update(core::Time::AtSeconds(0.51), Attitude(0.1));
  EXPECT_EQ(g_.interval_problem(),
            "ground mode machine: 0.500 s since the previous update (more than 0.100 s): integrated as it is");
  g_.Update(core::Time::AtSeconds(0.50), Attitude(0.1));
  EXPECT_EQ(g_.interval_problem(), "ground mode machine: time went back by 0.010000 s: taken as zero");
  g_.Update(core::Time::AtSeconds(0.52), Attitude(0.1));
  EXPECT_EQ(g_.interval_problem(), "");
}

}  // namespace
}  // namespace delta::supervision
