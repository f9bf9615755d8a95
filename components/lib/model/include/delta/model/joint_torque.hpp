#pragma once
// Joint torques of the static joint equation (paper eq. joint_motion) with the baselink as the
// floating base:
//   tau_joint = sum_seg J_seg^T m g  -  sum_i J_lambda_i^T [u_i; sigma_i u_i] lambda_i  -  J_c^T [f_c; 0]
// written as tau = gravity + per_thrust * lambda + per_contact * f_c, with f_c the contact force
// in the CoG frame. tau_j is the torque of actuator j on its child link about +z.
#include <Eigen/Core>

#include "delta/model/kinematics.hpp"

namespace delta::model {

// Translational (3 x (N-1)) Jacobian of point p_C (CoG frame) fixed to `link`, base fixed.
Eigen::Matrix<double, 3, Eigen::Dynamic> PointJacobian(const RobotDescription& d, const Kinematics& k, int link,
                                                       const Eigen::Vector3d& p_C);
// Rotational Jacobian (3 x (N-1)) of `link` (angular velocity per joint rate), base fixed.
Eigen::Matrix<double, 3, Eigen::Dynamic> RotationJacobian(const RobotDescription& d, const Kinematics& k, int link);

struct JointTorqueMap {
  Eigen::VectorXd gravity_Nm;    // N-1
  Eigen::MatrixXd per_thrust;    // (N-1) x N, Nm per N of thrust
  Eigen::MatrixXd d_per_thrust;  // column i: d(per_thrust col i)/d phi_i
  Eigen::MatrixXd per_contact;   // (N-1) x 3, Nm per N of contact force (CoG frame)
};

// `contact_link` < 0: no contact force term (zero columns).
void ComputeJointTorqueMap(const RobotDescription& d, const Kinematics& k, int contact_link,
                           const Eigen::Vector3d& p_contact_C, JointTorqueMap& map);

}  // namespace delta::model
