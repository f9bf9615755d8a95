#pragma once
// The force the robot exerts at a point on the world (a door handle, a button), estimated as the
// paper does for its door (section V-C: "from the target thrust, configuration of the robot at each
// time step, and the equilibrium of motion using the least squares method"). About the ground
// contact p_c, whose force has no moment there, the thrusts, gravity and the reaction F at the
// point p_e balance:
//   sum_i M_i f_i  +  (p_CoG - p_c) x m g  +  (p_e - p_c) x F  =  0.
// That fixes F up to its component along r = p_e - p_c (a squeeze along that line moves no
// moment); the least-squares F leaves it out. Quasi-static: the robot's own angular acceleration
// is taken as zero, so a fast turn shows up in the estimate.
#include <Eigen/Core>

#include "delta/model/rotor_geometry.hpp"

namespace delta::model {

struct ExertedForce {
  Eigen::Vector3d force_C = Eigen::Vector3d::Zero();  // by the robot on the world, {C} axes, N
  // The moment's component along r, which no force at p_e can balance (N m): large when the
  // contact is not where assumed or something else pushes on the robot.
  double unexplained_Nm = 0.0;
};

// `about_contact`: MakeRotorGeometry(d, k, p_contact_C); `weight_C`: the robot's weight m g in {C}
// (N), acting at the CoG, {C}'s origin.
ExertedForce EstimateExertedForce(const RotorGeometry& about_contact, const Eigen::VectorXd& thrust_N,
                                  const Eigen::VectorXd& phi, const Eigen::Vector3d& p_contact_C,
                                  const Eigen::Vector3d& p_point_C, const Eigen::Vector3d& weight_C);

}  // namespace delta::model
