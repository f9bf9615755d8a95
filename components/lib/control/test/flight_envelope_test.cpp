#include "delta/control/flight_envelope.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "delta/control/flight_control.hpp"

namespace delta::control {
namespace {

TEST(FlightEnvelopeTest, VerticalTargetNeverBelowItsFloor) {
  FlightController c;
  FlightStateInput s;
  s.p_W = Eigen::Vector3d(0, 0, 0.02);
  FlightReference r;
  r.p_W = Eigen::Vector3d(0, 0, -3.0);  // a reference far below the floor (the landing defect)
  bool bounded = false;
  const auto w =
      c.Update(DefaultFlightGains(), s, r, 3.6, Eigen::Matrix3d::Identity() * 0.1, 9.81, 0.01, true, 0.1, &bounded);
  EXPECT_TRUE(bounded);
  EXPECT_NEAR(w[2], 0.1 * 3.6 * 9.81, 1e-9);  // level: the CoG-frame z is the world's
  // Without the floor the same controller asks the rotors to pull down.
  FlightController unbounded;
  const auto w2 =
      unbounded.Update(DefaultFlightGains(), s, r, 3.6, Eigen::Matrix3d::Identity() * 0.1, 9.81, 0.01, true);
  EXPECT_LT(w2[2], 0.0);
  // A reference above: the floor does not act.
  r.p_W.z() = 0.5;
  FlightController up;
  bounded = true;
  up.Update(DefaultFlightGains(), s, r, 3.6, Eigen::Matrix3d::Identity() * 0.1, 9.81, 0.01, true, 0.1, &bounded);
  EXPECT_FALSE(bounded);
}

TEST(FlightEnvelopeTest, VectoringTakesTheBranchNearestThePreviousCommand) {
  EnvelopeLimits lim;
  lim.max_vectoring_step_rad = 0.125;
  Eigen::VectorXd out;
  // The gimbals are one turn up (after the ground): the solved 0.1 rad is 2 pi + 0.1 for them.
  const Eigen::Vector3d previous(2 * M_PI + 0.05, -0.02, 0.0);
  const Eigen::Vector3d solved(0.1, -0.05 + 2 * M_PI, -0.1);
  EXPECT_EQ(ContinueVectoring(solved, previous, lim, out), 0u);
  EXPECT_NEAR(out[0], 2 * M_PI + 0.1, 1e-12);
  EXPECT_NEAR(out[1], -0.05, 1e-12);
  EXPECT_NEAR(out[2], -0.1, 1e-12);
}

TEST(FlightEnvelopeTest, VectoringStepsAtTheRateLimitAndSaysWhich) {
  EnvelopeLimits lim;
  lim.max_vectoring_step_rad = 0.125;
  Eigen::VectorXd out;
  // The reported defect: all three angles turned by about pi in one tick.
  const Eigen::Vector3d previous(0.17, -0.03, -0.22), solved(3.08, 3.25, -2.82);
  const unsigned mask = ContinueVectoring(solved, previous, lim, out);
  EXPECT_EQ(mask, 0b111u);
  EXPECT_LE((out - previous).cwiseAbs().maxCoeff(), 0.125 + 1e-12);
  EXPECT_EQ(EnvelopeNote(false, 0.1, mask, 0.125, 0), "vectoring step of rotor(s) 1,2,3 limited to 0.125 rad");
}

TEST(FlightEnvelopeTest, NearTheEndOfTheMechanicalRangeTheOtherTurnIsTaken) {
  EnvelopeLimits lim;
  lim.mech_lower_rad = -3.5;
  lim.mech_upper_rad = 3.5;
  lim.max_vectoring_step_rad = 10.0;
  Eigen::VectorXd out;
  // Nearest to 3.3 is 3.7, outside the range: 3.7 - 2 pi instead.
  ContinueVectoring(Eigen::VectorXd::Constant(1, 3.7 - 2 * M_PI), Eigen::VectorXd::Constant(1, 3.3), lim, out);
  EXPECT_NEAR(out[0], 3.7 - 2 * M_PI, 1e-12);
}

TEST(FlightEnvelopeTest, DownwardThrustIsRemovedAndReported) {
  std::vector<Eigen::Vector3d> dir = {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0.6, -0.8),
                                      Eigen::Vector3d(1, 0, -0.01)};
  Eigen::VectorXd lambda(3);
  lambda << 10.0, 10.0, 10.0;
  EXPECT_NEAR(MaxDownwardThrust(dir, lambda), 8.0, 1e-12);
  // Rotor 3 pushes down by 0.1 N: within the 0.5 N bound.
  const unsigned mask = RemoveDownwardThrust(dir, 0.5, lambda);
  EXPECT_EQ(mask, 0b010u);
  EXPECT_EQ(lambda[1], 0.0);
  EXPECT_EQ(lambda[0], 10.0);
  EXPECT_EQ(lambda[2], 10.0);
  EXPECT_EQ(EnvelopeNote(true, 0.1, 0, 0.125, mask),
            "vertical force target raised to 10 % of the weight; downward thrust of rotor(s) 2 removed");
  EXPECT_EQ(EnvelopeNote(false, 0.1, 0, 0.125, 0), "");
}

}  // namespace
}  // namespace delta::control

namespace delta::control {
namespace {

TEST(FlightEnvelopeTest, ACutRotorReturnsStepByStep) {
  unsigned recovering = 0b010;
  Eigen::VectorXd previous(3), lambda(3);
  previous << 10.0, 0.0, 10.0;
  lambda << 10.5, 12.0, 9.0;  // rotor 2's gimbal has turned up: the solver wants 12 N at once
  EXPECT_EQ(ReturnCutThrust(previous, 1.0, recovering, lambda), 0b010u);
  EXPECT_DOUBLE_EQ(lambda[1], 1.0);
  EXPECT_DOUBLE_EQ(lambda[0], 10.5) << "rotors not cut are untouched";
  for (int k = 0; k < 20 && recovering; ++k) {
    previous = lambda;
    lambda[1] = 12.0;
    ReturnCutThrust(previous, 1.0, recovering, lambda);
    EXPECT_LE(lambda[1] - previous[1], 1.0 + 1e-12);
  }
  EXPECT_EQ(recovering, 0u);
  EXPECT_DOUBLE_EQ(lambda[1], 12.0);
  EXPECT_EQ(EnvelopeNote(false, 0.1, 0, 0.125, 0, 0b010), "thrust of rotor(s) 2 returning after a cut");
}

}  // namespace
}  // namespace delta::control
