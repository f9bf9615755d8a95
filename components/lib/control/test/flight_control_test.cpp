#include "delta/control/flight_control.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace delta::control {
namespace {

// A reference turning at 0.3 rad/s, the robot on it and turning with it: with the turn as
// feed-forward nothing brakes the robot (the damping acts on the rate error) and the torque is
// the reference's angular acceleration; without it the damping brakes the turn, which is the lag
// the grasping flight measured (0.26 rad on a 0.5 rad yaw step).
TEST(FlightControlTest, AYawTurnFedForwardIsNotBrakedByTheDamping) {
  const Eigen::Matrix3d I = Eigen::Vector3d(0.1, 0.2, 0.3).asDiagonal();
  FlightStateInput s;
  s.R_WC = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.w_C = Eigen::Vector3d(0, 0, 0.3);
  FlightReference r;
  r.yaw = 0.4;
  r.yaw_rate = 0.3;
  r.yaw_acc = 0.5;
  FlightController fed;
  const auto w = fed.Update(DefaultFlightGains(), s, r, 3.6, I, 9.81, 0.01, false);
  const Eigen::Vector3d expected = I * Eigen::Vector3d(0, 0, 0.5) + s.w_C.cross(I * s.w_C);
  EXPECT_LT((w.tail<3>() - expected).norm(), 1e-12);
  r.yaw_rate = r.yaw_acc = 0.0;
  FlightController braked;
  const auto b = braked.Update(DefaultFlightGains(), s, r, 3.6, I, 9.81, 0.01, false);
  EXPECT_NEAR(b[5], -0.3 * DefaultFlightGains().attitude.d.z() * I(2, 2), 1e-12) << "the damping on the absolute rate";
}

}  // namespace
}  // namespace delta::control
