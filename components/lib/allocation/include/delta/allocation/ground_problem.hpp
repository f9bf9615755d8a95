#pragma once
// Ground control allocation (paper eqs. sqp_control_cost_function..rolling_gimbal_range and
// Appendix A). Both formulations share one description: constraint blocks that are affine in the
// rotor forces f_i = lambda_i R_i u(phi_i), the joint torques tau and (formulation i) the contact
// force f_c, all in the CoG frame {C} (gravity-aligned, so {c0} has the same axes).
//   (i)  variables lambda, phi, tau, f_c: moment about the CoG, force balance, joint equation;
//        friction pyramid and no-lift-off on f_c.
//   (ii) variables lambda, phi, tau: f_c = m g e_z - sum f_i substituted (Appendix A); moment
//        about the contact point, joint equation; friction pyramid written on sum f_i.
// Cost: w_thrust |lambda|^2 + w_torque |tau|^2 + w_phi |phi - phi_current|^2.
#include <vector>

#include <Eigen/Core>

#include "delta/model/contact.hpp"
#include "delta/model/rotor_geometry.hpp"

namespace delta::allocation {

enum class GroundFormulation { kFullContactForce, kSubstitutedContactForce };  // (i), (ii)

// rows = sum_i L[i] f_i + Ltau tau + Lfc f_c + c   (Ltau/Lfc may have zero columns)
struct ConstraintBlock {
  std::vector<Eigen::MatrixXd> L;
  Eigen::MatrixXd Ltau, Lfc;
  Eigen::VectorXd c;
  int rows() const { return static_cast<int>(c.size()); }
};

// A known external force on the robot (end-effector push, grasp reaction), in the CoG frame.
struct ExternalForce {
  int link = 0;
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_C = Eigen::Vector3d::Zero();
};

struct GroundWeights {
  double thrust = 1.0;
  double torque = 0.1;
  double phi = 0.5;
};

struct GroundProblem {
  model::RotorGeometry g;  // moments about the CoG (M_cog) and the contact point (M)
  int n = 0, n_joints = 0;
  Eigen::Vector3d p_contact_C = Eigen::Vector3d::Zero();
  double mass_kg = 0.0, gravity = 9.80665, mu = 0.5;
  double tau_max = 0.0;
  double lift_margin_N = 0.1;  // f_c,z >= margin: strictly no lift-off
  bool vertical = false;       // 0 < phi_i < pi (outward-facing rotors when standing)
  double vertical_margin_rad = 1e-3;
  // Per rotor, when vertical: the outward range widened to these (empty: [0, pi] for every rotor),
  // e.g. while a rotor that turned inward comes back at a bounded rate.
  Eigen::VectorXd vertical_lower, vertical_upper;
  Eigen::Vector3d tau_des = Eigen::Vector3d::Zero();  // I(PID + ff) + w x I w, about the CoG
  Eigen::VectorXd phi_current;
  GroundWeights weights;
  // Known external forces: their sum, moment about the CoG and joint torques are constants.
  std::vector<ExternalForce> external;
  Eigen::Vector3d external_force = Eigen::Vector3d::Zero();
  Eigen::Vector3d external_moment = Eigen::Vector3d::Zero();
  // Joint torque: tau = tau_gravity + sum K[i] f_i + Kc f_c (tau_gravity includes the external
  // forces' share).
  Eigen::VectorXd tau_gravity;
  std::vector<Eigen::MatrixXd> K;
  Eigen::MatrixXd Kc;

  // Blocks of each formulation (built by MakeGroundProblem).
  ConstraintBlock eq_full, ineq_full, eq_sub, ineq_sub;
};

// Builds the problem for the current shape; `contact` from model::ComputeContactPoint.
GroundProblem MakeGroundProblem(const model::RobotDescription& d, const model::Kinematics& k,
                                const model::ContactPoint& contact, const Eigen::Vector3d& tau_des,
                                const Eigen::VectorXd& phi_current, const GroundWeights& w, bool vertical,
                                const std::vector<ExternalForce>& external = {});

// Another demanded torque about the CoG for the same problem, in place (its equality constants
// shifted; nothing else depends on it).
void SetDemandedTorque(GroundProblem& p, const Eigen::Vector3d& tau_des);

// The range of each rotor's vectoring angle in this problem: the outward range when vertical
// (or its per-rotor widening; `vertical_margin` inside it), else the geometry's. Filled in place
// (the solvers' workspaces).
void VectoringRange(const GroundProblem& p, Eigen::VectorXd& lower, Eigen::VectorXd& upper,
                    double vertical_margin = 0.0);

// Contact force implied by (ii) for given thrusts: m g e_z - sum f_i.
Eigen::Vector3d SubstitutedContactForce(const GroundProblem& p, const Eigen::VectorXd& lambda,
                                        const Eigen::VectorXd& phi);
// Joint torques implied by the joint equation for (lambda, phi, f_c).
Eigen::VectorXd JointTorques(const GroundProblem& p, const Eigen::VectorXd& lambda, const Eigen::VectorXd& phi,
                             const Eigen::Vector3d& fc);

// Exact check of a candidate in the (ii) sense: moment residual about the CoG with the implied
// contact force, and the largest violation of friction, lift-off, thrust, torque and range limits.
struct GroundCheck {
  double moment_residual = 0.0;
  double max_violation = 0.0;
  double friction_ratio = 0.0;  // max(|f_x|, |f_y|) / f_z of the implied contact force
};
GroundCheck CheckGroundSolution(const GroundProblem& p, const Eigen::VectorXd& lambda, const Eigen::VectorXd& phi);

double GroundCost(const GroundProblem& p, const Eigen::VectorXd& lambda, const Eigen::VectorXd& phi,
                  const Eigen::VectorXd& tau);

}  // namespace delta::allocation
