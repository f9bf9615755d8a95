#include "delta/supervision/grasp_monitor.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace delta::supervision {
namespace {

using ::testing::HasSubstr;

msg::ServoStates Joints(double q1, double q2, double load1, double load2) {
  msg::ServoStates s{};
  s.count = 3;
  s.servos[0] = {.index = 0, .kind = delta_msg_SERVO_GIMBAL, .link = 0};
  s.servos[1] = {.index = 1, .kind = delta_msg_SERVO_JOINT, .link = 0, .angle_rad = q1, .load_frac = load1};
  s.servos[2] = {.index = 3, .kind = delta_msg_SERVO_JOINT, .link = 1, .angle_rad = q2, .load_frac = load2};
  return s;
}

const Eigen::Vector2d kOpen(1.6, 1.6), kClose(2.0, 2.0);

// Failed, saying `why`, and the joints commanded back open.
void ExpectFailedOpen(const GraspMonitor& g, const std::string& why) {
  EXPECT_EQ(g.state(), delta_msg_GRASP_FAILED);
  EXPECT_THAT(g.status(), HasSubstr(why));
  EXPECT_EQ(g.joint_targets(), Eigen::VectorXd(kOpen));
  EXPECT_EQ(g.mass_kg(), 0.0);
}

// The end links stop on the box short of their closing angles and the servos stay loaded: held
// after hold_s, with the mass; the load falling off later is a lost grasp and the joints open.
TEST(GraspMonitorTest, HeldWhenTheLoadHoldsAndLostWhenItFalls) {
  GraspMonitor g;
  g.Close(kOpen, kClose, 0.2, 10.0);
  EXPECT_EQ(g.state(), delta_msg_GRASP_CLOSING);
  EXPECT_EQ(g.mass_kg(), 0.0) << "no payload until held";
  double t = 10.0;
  for (; t < 10.5; t += 0.01) g.Update(t, Joints(1.7 + 0.2 * (t - 10.0), 1.7 + 0.2 * (t - 10.0), 0.05, 0.05), true);
  EXPECT_EQ(g.state(), delta_msg_GRASP_CLOSING);
  for (; t < 10.9; t += 0.01) g.Update(t, Joints(1.85, 1.86, 0.4, 0.35), true);
  EXPECT_EQ(g.state(), delta_msg_GRASP_HELD) << g.status();
  EXPECT_THAT(g.status(), HasSubstr("holding"));
  EXPECT_EQ(g.mass_kg(), 0.2);
  EXPECT_EQ(g.joint_targets(), Eigen::VectorXd(kClose));
  const double held_at = t;
  for (; g.state() == delta_msg_GRASP_HELD && t < 11.3; t += 0.01) g.Update(t, Joints(1.85, 1.86, 0.02, 0.35), true);
  ExpectFailedOpen(g, "grasp lost: the joints' squeeze fell to -3 % of stall");
  EXPECT_LT(t - held_at, 0.13) << "lost within lost_s (0.1 s): the model drops the mass at once";
}

// 0.6 kg in a grip whose servos squeeze 0.4 of stall: at the holding shape's lever that is too
// little to carry it with the margin, so the grasp fails when it would count as held (the hand
// still has the object) and says the numbers; 0.1 kg in the same grip is held.
TEST(GraspMonitorTest, AGripTooWeakForTheMassFailsBeforeItCountsAsHeld) {
  const GripCheck grip{Eigen::Vector2d(0.6, 0.5), 6.8, 1.0, 9.80665, 2.0};  // 0.5 Nm per N: 2.72 / 0.5 N
  for (const double mass : {0.6, 0.1}) {
    GraspMonitor g;
    g.Close(kOpen, kClose, mass, 10.0, grip);
    double t = 10.0;
    for (; t < 10.2; t += 0.01) g.Update(t, Joints(1.7, 1.7, 0.0, 0.0), true);
    for (; t < 10.6; t += 0.01) g.Update(t, Joints(1.85, 1.86, 0.4, 0.4), true);
    if (mass > 0.5) {
      ExpectFailedOpen(g, "the squeeze (4.5 N a side at mu 1.00) carries 0.46 kg with a margin of 2.0");
    } else {
      EXPECT_EQ(g.state(), delta_msg_GRASP_HELD) << g.status();
    }
  }
}

// The object slipping out: the servos close past where they held it before their load falls.
TEST(GraspMonitorTest, AJointClosingPastItsGripIsALostGraspAtOnce) {
  GraspMonitor g;
  g.Close(kOpen, kClose, 0.6, 10.0);
  double t = 10.0;
  for (; t < 10.2; t += 0.01) g.Update(t, Joints(1.7, 1.7, 0.05, 0.05), true);  // closing, unloaded
  for (; t < 10.6; t += 0.01) g.Update(t, Joints(1.85, 1.86, 0.4, 0.35), true);
  ASSERT_EQ(g.state(), delta_msg_GRASP_HELD) << g.status();
  g.Update(t += 0.01, Joints(1.86, 1.86, 0.4, 0.35), true);
  EXPECT_EQ(g.state(), delta_msg_GRASP_HELD) << "within reached_rad of the grip";
  g.Update(t += 0.01, Joints(1.88, 1.86, 0.4, 0.35), true);
  ExpectFailedOpen(g, "grasp lost: a joint closed 0.030 rad past where it held the object");
}

TEST(GraspMonitorTest, ClosingOnNothingOrTooLongFailsAndOpens) {
  GraspMonitor g;
  g.Close(kOpen, kClose, 0.0, 0.0);
  g.Update(0.1, Joints(1.99, 1.995, 0.03, 0.02), true);
  ExpectFailedOpen(g, "closed to their angles without meeting anything");

  g.Close(kOpen, kClose, 0.0, 0.0);
  for (double t = 0.0; t < 7.0; t += 0.01) g.Update(t, Joints(1.8, 1.8, 0.1, 0.1), true);  // stuck, barely loaded
  ExpectFailedOpen(g, "not holding after 6.0 s");
}

// The joints' own load before closing (lying in the standard shape the twin reads 0.44 of stall)
// is not a grasp: only what they gain towards closing counts.
TEST(GraspMonitorTest, TheLoadTheJointsCarriedBeforeClosingIsNotASqueeze) {
  GraspMonitor g;
  g.Close(kOpen, kClose, 0.0, 0.0);
  for (double t = 0.0; t < 1.0; t += 0.01) g.Update(t, Joints(1.7, 1.7, 0.44, 0.44), true);
  EXPECT_EQ(g.state(), delta_msg_GRASP_CLOSING) << g.status();
  g.Update(1.0, Joints(1.995, 1.995, 0.45, 0.44), true);
  ExpectFailedOpen(g, "without meeting anything (squeeze 0 %");
}

TEST(GraspMonitorTest, WithoutServoStatesTheGraspFailsAndReleaseOpens) {
  GraspMonitor g;
  g.Close(kOpen, kClose, 0.0, 0.0);
  g.Update(0.1, Joints(1.8, 1.8, 0.5, 0.5), false);
  ExpectFailedOpen(g, "no joint servo states");
  g.Close(kOpen, kClose, 0.0, 0.0);
  EXPECT_EQ(g.Release("released"), Eigen::VectorXd(kOpen));
  EXPECT_EQ(g.state(), delta_msg_GRASP_OPEN);
  EXPECT_FALSE(g.engaged());
}

}  // namespace
}  // namespace delta::supervision
