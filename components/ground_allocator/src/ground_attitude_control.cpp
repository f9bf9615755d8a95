#include "delta/ground_allocator/ground_attitude_control.hpp"

#include "delta/flight_allocator/flight_control.hpp"

namespace delta::ground {

Eigen::Vector3d GroundAttitudeController::Update(const flight::PidGains& g, const Eigen::Matrix3d& R_WC, const Eigen::Vector3d& w_C,
                                                 const GroundAttitudeReference& r, const Eigen::Matrix3d& I_C, double dt, bool integrate) {
  const Eigen::Vector3d e_R = flight::FlightController::AttitudeError(R_WC, r.yaw);
  const Eigen::Vector3d alpha = pid_.Update(g, e_R, r.w_C - w_C, dt, integrate) + r.wdot_C;
  return I_C * alpha + w_C.cross(I_C * w_C);
}

}  // namespace delta::ground
