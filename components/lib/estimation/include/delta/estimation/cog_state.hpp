#pragma once
// The robot state at the CoG, the paper's control point: the filter's baselink estimate moved to
// the CoG of the current shape, and the ground contact point in the world.
#include <Eigen/Geometry>

#include "delta/estimation/pose_filter.hpp"
#include "delta/model/contact.hpp"
#include "delta/model/kinematics.hpp"

namespace delta::estimation {

struct CogState {
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  // CoG position
  Eigen::Vector3d v_WC = Eigen::Vector3d::Zero();  // CoG velocity (baselink velocity + w x r)
  Eigen::Quaterniond q_WC = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_C = Eigen::Vector3d::Zero();  // angular velocity in the CoG frame
};

// `k` holds the kinematics of the shape, in the CoG frame the controllers use.
CogState CogStateFromBaselink(const PoseEstimate& x, const model::Kinematics& k);

struct WorldContact {
  model::ContactPoint point;                      // in the gravity-aligned CoG frame
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // in the world
};

// The lowest point of the frames for the measured attitude (roll, pitch of R_WB): the kinematics
// of (q, phi) are computed into `gravity_aligned`, a workspace of the caller's (not a copy per
// sample).
WorldContact ContactInWorld(const model::RobotDescription& d, model::Kinematics& gravity_aligned,
                            const Eigen::VectorXd& q, const Eigen::VectorXd& phi, const Eigen::Matrix3d& R_WB,
                            const Eigen::Vector3d& p_WC);

}  // namespace delta::estimation
