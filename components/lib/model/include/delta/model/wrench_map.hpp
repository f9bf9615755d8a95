#pragma once
// The wrench map Q(q, phi) of the paper (eq. Q_definition): column i = [u_i; p_i x u_i + sigma_i u_i]
// in the CoG frame, so that [f; tau] = Q lambda. Its derivative with respect to phi affects only
// column i (d/dphi_i).
#include <Eigen/Core>

#include "delta/model/kinematics.hpp"

namespace delta::model {

using WrenchMap = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// Q about the CoG. `Q` is resized to 6 x N.
void ComputeWrenchMap(const RobotDescription& d, const Kinematics& k, WrenchMap& Q);
// Column i of the result is dQ_i/dphi_i at a fixed CoG. Turning gimbal i also moves the CoG
// (its mass is off the gimbal axis), which changes every column by ~1e-4 of its moment arm; the
// allocators recompute the kinematics from the measured angles each tick, so within one solve the
// CoG is held, and column i stays a function of phi_i alone (what the per-thruster solver needs).
void ComputeWrenchMapDerivative(const RobotDescription& d, const Kinematics& k, WrenchMap& dQ);
// Moments of unit thrusts about point `p_C` (3 x N): (p_i - p) x u_i + sigma_i u_i, and d/dphi.
void ComputeMomentMapAbout(const RobotDescription& d, const Kinematics& k, const Eigen::Vector3d& p_C,
                           Eigen::Matrix<double, 3, Eigen::Dynamic>& M,
                           Eigen::Matrix<double, 3, Eigen::Dynamic>* dM = nullptr);

// The rotational columns of pinv(Q) (N x 3): thrust per rotor for a unit torque about the CoG,
// what the board's own attitude loop multiplies its torque by (torque_allocation_inv).
Eigen::Matrix<double, Eigen::Dynamic, 3> TorqueAllocationInverse(const WrenchMap& Q);

}  // namespace delta::model
