#include "delta/control/flight_control.hpp"

#include <limits>

#include "delta/control/flight_envelope.hpp"

namespace delta::control {

FlightGains DefaultFlightGains() {
  FlightGains g;
  g.position.p << 5.0, 5.0, 5.0;
  g.position.i << 1.0, 1.0, 1.5;
  g.position.d << 3.0, 3.0, 2.5;
  g.position.i_limit << 4.0, 4.0, 25.0;
  g.position.out_limit << 12.0, 12.0, 25.0;
  g.attitude.p << 15.0, 15.0, 4.0;
  g.attitude.i << 1.0, 1.0, 2.0;
  g.attitude.d << 2.0, 2.0, 6.0;
  g.attitude.i_limit << 50.0, 50.0, 20.0;
  g.attitude.out_limit << 50.0, 50.0, 20.0;
  return g;
}

Eigen::Vector3d FlightController::AttitudeError(const Eigen::Matrix3d& R, double yaw_des) {
  const Eigen::Matrix3d Rd = Eigen::AngleAxisd(yaw_des, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d E = Rd.transpose() * R - R.transpose() * Rd;
  return -0.5 * Eigen::Vector3d(E(2, 1), E(0, 2), E(1, 0));
}

Eigen::Matrix<double, 6, 1> FlightController::Update(const FlightGains& g, const FlightStateInput& s,
                                                     const FlightReference& r, double mass, const Eigen::Matrix3d& I,
                                                     double gravity, double dt, bool integrate,
                                                     double min_lift_fraction, bool* lift_bounded) {
  const Eigen::Vector3d e_p = r.p_W - s.p_W, e_v = r.v_W - s.v_W;
  Eigen::Vector3d acc = r.a_W + position_.Update(g.position, e_p, e_v, dt, integrate) + Eigen::Vector3d(0, 0, gravity);
  const bool bounded = BoundVerticalAcceleration(acc, min_lift_fraction * gravity);
  if (lift_bounded) *lift_bounded = bounded;
  const Eigen::Vector3d e_R = AttitudeError(s.R_WC, r.yaw);
  // The damping acts on the rate error: against the absolute rate it would brake a turning
  // reference (a lag of D/P times the turn rate: 0.47 rad at 0.31 rad/s with the yaw gains).
  const Eigen::Vector3d w_ref_C = s.R_WC.transpose() * Eigen::Vector3d(0, 0, r.yaw_rate);
  const Eigen::Vector3d alpha = s.R_WC.transpose() * Eigen::Vector3d(0, 0, r.yaw_acc) +
                                attitude_.Update(g.attitude, e_R, w_ref_C - s.w_C, dt, integrate);
  Eigen::Matrix<double, 6, 1> w;
  w.head<3>() = mass * s.R_WC.transpose() * acc;
  w.tail<3>() = I * alpha + s.w_C.cross(I * s.w_C);
  return w;
}

void FlightController::Reset() {
  position_.Reset();
  attitude_.Reset();
}

}  // namespace delta::control
