#include "delta/model/joint_torque.hpp"

#include <Eigen/Geometry>

namespace delta::model {

namespace {

// +1 if `link` moves with joint j when the baselink is held (distal side), sign of its motion
// for +q_j; 0 otherwise. Joint j joins links j and j+1.
int DistalSign(int baselink, int joint, int link) {
  if (joint >= baselink) return link > joint ? 1 : 0;
  return link <= joint ? -1 : 0;
}

}  // namespace

Eigen::Matrix<double, 3, Eigen::Dynamic> PointJacobian(const RobotDescription& d, const Kinematics& k, int link,
                                                       const Eigen::Vector3d& p_C) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> J = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, d.joint_count());
  for (int j = 0; j < d.joint_count(); ++j) {
    const int s = DistalSign(d.baselink, j, link);
    if (s == 0) continue;
    const size_t child = static_cast<size_t>(j + 1);
    const Eigen::Vector3d z = k.R_CL[child].col(2);
    J.col(j) = s * z.cross(p_C - k.p_CL_C[child]);
  }
  return J;
}

Eigen::Matrix<double, 3, Eigen::Dynamic> RotationJacobian(const RobotDescription& d, const Kinematics& k, int link) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> J = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, d.joint_count());
  for (int j = 0; j < d.joint_count(); ++j) {
    const int s = DistalSign(d.baselink, j, link);
    if (s != 0) J.col(j) = s * k.R_CL[static_cast<size_t>(j + 1)].col(2);
  }
  return J;
}

void ComputeJointTorqueMap(const RobotDescription& d, const Kinematics& k, int contact_link,
                           const Eigen::Vector3d& p_contact_C, JointTorqueMap& map) {
  const int n = d.link_count();
  const int nj = d.joint_count();
  map.gravity_Nm = Eigen::VectorXd::Zero(nj);
  map.per_thrust.resize(nj, n);
  map.d_per_thrust.resize(nj, n);
  map.per_contact = Eigen::MatrixXd::Zero(nj, 3);
  // In {C} gravity is -g e_z (the CoG frame keeps only the yaw of the baselink).
  const Eigen::Vector3d up(0, 0, d.gravity_mps2);
  for (size_t b = 0; b < k.body_link.size(); ++b) {
    map.gravity_Nm += PointJacobian(d, k, k.body_link[b], k.p_CBodyCom_C[b]).transpose() * (k.body_mass_kg[b] * up);
  }
  for (int i = 0; i < n; ++i) {
    const size_t s = static_cast<size_t>(i);
    const auto Jp = PointJacobian(d, k, i, k.p_CRotor_C[s]);
    const auto Jr = RotationJacobian(d, k, i);
    const double sigma = d.links[s].rotor.sigma();
    map.per_thrust.col(i) = -(Jp.transpose() * k.u_C[s] + Jr.transpose() * (sigma * k.u_C[s]));
    map.d_per_thrust.col(i) = -(Jp.transpose() * k.du_dphi_C[s] + Jr.transpose() * (sigma * k.du_dphi_C[s]));
  }
  if (contact_link >= 0) map.per_contact = -PointJacobian(d, k, contact_link, p_contact_C).transpose();
}

}  // namespace delta::model
