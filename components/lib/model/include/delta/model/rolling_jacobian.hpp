#pragma once
// The Jacobians of the whole-body inverse kinematics with rolling contact (paper, section
// "Inverse Kinematics"): standing on the arc of the contacting link, a point fixed to a link
// moves by
//   delta p = J_theta delta theta + J_q delta q
// where theta rolls the contacting link's arc on the ground without slipping (a rotation about
// the arc plane's normal) and q moves the joints with the contacting link held.
// Rolling without slip is a rotation about the instantaneous contact point c, so
// J_theta = n x (p - c). The paper writes the same as the rotation about the frame's centre o
// plus the centre's travel r delta theta: n x (p - o) + n x (o - c), |o - c| = r.
#include <Eigen/Core>

#include "delta/model/contact.hpp"

namespace delta::model {

struct RollingJacobian {
  int contact_link = -1;
  Eigen::Vector3d contact_C = Eigen::Vector3d::Zero();  // c, CoG frame
  Eigen::Vector3d axis_C = Eigen::Vector3d::UnitZ();    // n: the contacting arc plane's normal
  Eigen::Vector3d J_theta = Eigen::Vector3d::Zero();    // d p / d theta
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_q;         // d p / d q, contacting link held (3 x (N-1))
};

// For the point p_C (CoG frame) fixed to `link`, at the contact `c` of kinematics `k`.
// Throws std::invalid_argument for an invalid contact, a degenerate one (the arc plane lies flat:
// rolling is undefined) or a link out of range.
RollingJacobian ComputeRollingJacobian(const RobotDescription& d, const Kinematics& k, const ContactPoint& c, int link,
                                       const Eigen::Vector3d& p_C);

// Centre of `link`'s arc in the CoG frame.
Eigen::Vector3d ArcCentre(const RobotDescription& d, const Kinematics& k, int link);

}  // namespace delta::model
