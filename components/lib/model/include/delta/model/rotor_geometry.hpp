#pragma once
// Per-call precomputed rotor geometry shared by all allocation solvers: everything that depends
// on the shape (q) and the reference point, computed once per control tick and never inside a
// solver callback. Thruster i exerts f_i = lambda_i R_i u_L(phi_i) (CoG frame) and the moment
// M_i f_i about the reference point, M_i = skew(p_i - p_ref) + sigma_i I.
#include <vector>

#include <Eigen/Core>

#include "delta/model/kinematics.hpp"

namespace delta::model {

struct RotorGeometry {
  int n = 0;
  std::vector<Eigen::Matrix3d> R;      // R_CL_i
  std::vector<Eigen::Matrix3d> M;      // moment map about the reference point
  std::vector<Eigen::Matrix3d> M_cog;  // moment map about the CoG
  Eigen::VectorXd tilt_rad, max_thrust_N;
  double phi_lower = -M_PI, phi_upper = M_PI;

  // u_L(phi) and its derivative, in the link frame.
  static Eigen::Vector3d Dir(double tilt, double phi);
  static Eigen::Vector3d DirDerivative(double tilt, double phi);
};

// Reference point p_ref_C (CoG frame): the CoG in flight (zero), the contact point on the ground.
RotorGeometry MakeRotorGeometry(const model::RobotDescription& d, const model::Kinematics& k,
                                const Eigen::Vector3d& p_ref_C = Eigen::Vector3d::Zero());

// Wrench about the CoG (force; moment about the CoG) and moment about the reference point.
Eigen::Matrix<double, 6, 1> WrenchAtCog(const RotorGeometry& g, const Eigen::VectorXd& lambda,
                                        const Eigen::VectorXd& phi);
Eigen::Vector3d MomentAboutReference(const RotorGeometry& g, const Eigen::VectorXd& lambda, const Eigen::VectorXd& phi);
Eigen::Vector3d TotalForce(const RotorGeometry& g, const Eigen::VectorXd& lambda, const Eigen::VectorXd& phi);

}  // namespace delta::model
