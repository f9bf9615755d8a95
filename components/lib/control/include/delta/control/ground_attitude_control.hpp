#pragma once
// The paper's ground attitude law (section "Ground Control", eq. ground_mode_attitude_pid) in the
// form the original platform runs it (original-platform.md section 2.1, step 4):
//   alpha   = Kp e_R + Ki int e_R + Kd e_w + wdot_ff            (commanded CoG frame)
//   tau_des = I_cp alpha + w x I_cp w,   I_cp = I_C + m (|r|^2 1 - r r^T),  r = CoG -> contact
// The inertia is taken about the contact point because the robot pivots there: the allocation
// substitutes the contact force quasi-statically (f_c = m g - sum f_i, formulation (ii)), which
// leaves out the force m a_G that accelerates the CoG about the pivot; its moment about the CoG
// is the m (|r|^2 1 - r r^T) alpha part. With I_C alone the stand-up gets a sixth of the
// feedback it needs. The CoG frame of the attitude error is the baselink with the commanded
// roll and pitch removed, so the desired CoG attitude is level at the commanded yaw and e_R is
// the flight controller's error.
#include <Eigen/Core>

#include "delta/control/pid.hpp"

namespace delta::control {

struct GroundAttitudeReference {
  double yaw = 0.0;
  Eigen::Vector3d w_C = Eigen::Vector3d::Zero();     // feed-forward angular velocity, CoG frame
  Eigen::Vector3d wdot_C = Eigen::Vector3d::Zero();  // feed-forward angular acceleration
};

class GroundAttitudeController {
 public:
  // Commanded angular acceleration in the commanded CoG frame (R_WC: that frame's attitude).
  Eigen::Vector3d AngularAcceleration(const control::PidGains& g, const Eigen::Matrix3d& R_WC,
                                      const Eigen::Vector3d& w_C, const GroundAttitudeReference& r, double dt,
                                      bool integrate);
  void Reset() { pid_.Reset(); }
  void ScaleIntegralAxis(int k, double factor) { pid_.ScaleIntegralAxis(k, factor); }
  double IntegralAxis(int k) const { return pid_.integral()[k]; }
  // The gains change from `from` to `to` (Pid3::RescaleIntegral).
  void RescaleIntegral(const control::PidGains& from, const control::PidGains& to) {
    pid_.RescaleIntegral(from.i, to.i);
  }

 private:
  control::Pid3 pid_;
};

// I_C moved to the contact point p_contact (both about/in the same frame, relative to the CoG).
Eigen::Matrix3d InertiaAboutContact(const Eigen::Matrix3d& I_C, double mass_kg, const Eigen::Vector3d& p_contact);

// tau_des = I_cp alpha + w x I_cp w.
Eigen::Vector3d PivotTorque(const Eigen::Matrix3d& I_cp, const Eigen::Vector3d& alpha, const Eigen::Vector3d& w);

}  // namespace delta::control
