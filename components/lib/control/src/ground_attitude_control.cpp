#include "delta/control/ground_attitude_control.hpp"

#include "delta/control/flight_control.hpp"

namespace delta::control {

Eigen::Vector3d GroundAttitudeController::AngularAcceleration(const control::PidGains& g, const Eigen::Matrix3d& R_WC,
                                                              const Eigen::Vector3d& w_C,
                                                              const GroundAttitudeReference& r, double dt,
                                                              bool integrate) {
  const Eigen::Vector3d e_R = control::FlightController::AttitudeError(R_WC, r.yaw);
  return pid_.Update(g, e_R, r.w_C - w_C, dt, integrate) + r.wdot_C;
}

Eigen::Matrix3d InertiaAboutContact(const Eigen::Matrix3d& I_C, double mass_kg, const Eigen::Vector3d& p_contact) {
  return I_C + mass_kg * (p_contact.squaredNorm() * Eigen::Matrix3d::Identity() - p_contact * p_contact.transpose());
}

Eigen::Vector3d PivotTorque(const Eigen::Matrix3d& I_cp, const Eigen::Vector3d& alpha, const Eigen::Vector3d& w) {
  return I_cp * alpha + w.cross(I_cp * w);
}

}  // namespace delta::control
