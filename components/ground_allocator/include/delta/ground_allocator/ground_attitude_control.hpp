#pragma once
// The paper's ground attitude law (section "Ground Control", eq. ground_mode_attitude_pid):
//   tau_des = I (Kp e_R + Ki int e_R + Kd e_w + wdot_ff) + w x I w
// about the CoG, in the CoG frame; the contact force's moment about the CoG (the paper's last
// term) is taken by the allocation, which balances moments about the contact point with the
// contact force substituted (formulation (ii)). The CoG frame is the baselink with the desired
// roll and pitch removed, so the desired CoG attitude is level at the commanded yaw and e_R is
// the flight controller's error.
#include <Eigen/Core>

#include "delta/flight_allocator/pid.hpp"

namespace delta::ground {

struct GroundAttitudeReference {
  double yaw = 0.0;
  Eigen::Vector3d w_C = Eigen::Vector3d::Zero();      // feed-forward angular velocity, CoG frame
  Eigen::Vector3d wdot_C = Eigen::Vector3d::Zero();   // feed-forward angular acceleration
};

class GroundAttitudeController {
 public:
  Eigen::Vector3d Update(const flight::PidGains& g, const Eigen::Matrix3d& R_WC, const Eigen::Vector3d& w_C, const GroundAttitudeReference& r,
                         const Eigen::Matrix3d& I_C, double dt, bool integrate);
  void Reset() { pid_.Reset(); }

 private:
  flight::Pid3 pid_;
};

}  // namespace delta::ground
