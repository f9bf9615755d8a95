#include "delta/allocation/ground_problem.hpp"

#include <cmath>

#include "delta/model/joint_torque.hpp"

namespace delta::allocation {

namespace {

using model::Skew;

ConstraintBlock Empty(int rows, int n, int nj, bool with_tau, bool with_fc) {
  ConstraintBlock b;
  b.L.assign(static_cast<size_t>(n), Eigen::MatrixXd::Zero(rows, 3));
  b.Ltau = Eigen::MatrixXd::Zero(rows, with_tau ? nj : 0);
  b.Lfc = Eigen::MatrixXd::Zero(rows, with_fc ? 3 : 0);
  b.c = Eigen::VectorXd::Zero(rows);
  return b;
}

// Friction pyramid and no-lift-off as rows on a force vector x: a . x + c <= 0.
// On the contact force f_c: -f_z + margin <= 0, +-f_x - mu f_z <= 0, +-f_y - mu f_z <= 0.
Eigen::Matrix<double, 5, 3> FrictionRows(double mu) {
  Eigen::Matrix<double, 5, 3> A;
  A << 0, 0, -1, 1, 0, -mu, -1, 0, -mu, 0, 1, -mu, 0, -1, -mu;
  return A;
}

}  // namespace

GroundProblem MakeGroundProblem(const model::RobotDescription& d, const model::Kinematics& k,
                                const model::ContactPoint& contact, const Eigen::Vector3d& tau_des,
                                const Eigen::VectorXd& phi_current, const GroundWeights& w, bool vertical,
                                const std::vector<ExternalForce>& external) {
  GroundProblem p;
  p.g = model::MakeRotorGeometry(d, k, contact.p_C);
  p.n = d.link_count();
  p.n_joints = d.joint_count();
  p.p_contact_C = contact.p_C;
  p.mass_kg = k.mass_kg;
  p.gravity = d.gravity_mps2;
  p.mu = d.friction_mu;
  p.tau_max = d.joint.stall_torque_Nm;
  p.vertical = vertical;
  p.tau_des = tau_des;
  p.phi_current = phi_current;
  p.weights = w;
  model::JointTorqueMap map;
  model::ComputeJointTorqueMap(d, k, contact.link, contact.p_C, map);
  p.tau_gravity = map.gravity_Nm;
  p.Kc = map.per_contact;
  p.external = external;
  for (const auto& e : external) {
    p.external_force += e.f_C;
    p.external_moment += e.p_C.cross(e.f_C);
    p.tau_gravity += -model::PointJacobian(d, k, e.link, e.p_C).transpose() * e.f_C;
  }
  for (int i = 0; i < p.n; ++i) {
    const size_t s = static_cast<size_t>(i);
    const auto Jp = model::PointJacobian(d, k, i, k.p_CRotor_C[s]);
    const auto Jr = model::RotationJacobian(d, k, i);
    p.K.push_back(-(Jp.transpose() + d.links[s].rotor.sigma() * Jr.transpose()));
  }
  const int n = p.n, nj = p.n_joints;
  // Ground reaction when the thrusts carry nothing: weight minus the known external forces.
  const Eigen::Vector3d mg = Eigen::Vector3d(0, 0, p.mass_kg * p.gravity) - p.external_force;
  const auto fr = FrictionRows(p.mu);
  // (i): moment about the CoG, force balance, joint equation; friction on f_c.
  p.eq_full = Empty(6 + nj, n, nj, true, true);
  for (int i = 0; i < n; ++i) {
    auto& L = p.eq_full.L[static_cast<size_t>(i)];
    L.block(0, 0, 3, 3) = p.g.M_cog[static_cast<size_t>(i)];
    L.block(3, 0, 3, 3) = Eigen::Matrix3d::Identity();
    L.block(6, 0, nj, 3) = -p.K[static_cast<size_t>(i)];
  }
  p.eq_full.Lfc.block(0, 0, 3, 3) = Skew(p.p_contact_C);
  p.eq_full.Lfc.block(3, 0, 3, 3) = Eigen::Matrix3d::Identity();
  p.eq_full.Lfc.block(6, 0, nj, 3) = -p.Kc;
  p.eq_full.Ltau.block(6, 0, nj, nj) = Eigen::MatrixXd::Identity(nj, nj);
  p.eq_full.c << p.external_moment - tau_des, -mg, -p.tau_gravity;
  p.ineq_full = Empty(5, n, nj, true, true);
  p.ineq_full.Lfc = fr;
  p.ineq_full.c << p.lift_margin_N, 0, 0, 0, 0;
  // (ii): f_c = m g e_z - F substituted. Moment about the contact point (the gravity moment
  // moves to the constant), joint equation with Kc (mg e_z - F), friction rows on -F + mg e_z.
  p.eq_sub = Empty(3 + nj, n, nj, true, false);
  for (int i = 0; i < n; ++i) {
    auto& L = p.eq_sub.L[static_cast<size_t>(i)];
    L.block(0, 0, 3, 3) = p.g.M[static_cast<size_t>(i)];
    L.block(3, 0, nj, 3) = -(p.K[static_cast<size_t>(i)] - p.Kc);
  }
  p.eq_sub.Ltau.block(3, 0, nj, nj) = Eigen::MatrixXd::Identity(nj, nj);
  p.eq_sub.c << -(tau_des - p.p_contact_C.cross(mg) - p.external_moment), -(p.tau_gravity + p.Kc * mg);
  p.ineq_sub = Empty(5, n, nj, true, false);
  for (int i = 0; i < n; ++i) p.ineq_sub.L[static_cast<size_t>(i)] = -fr;
  p.ineq_sub.c = fr * mg;
  p.ineq_sub.c[0] += p.lift_margin_N;
  return p;
}

Eigen::Vector3d SubstitutedContactForce(const GroundProblem& p, const Eigen::VectorXd& lambda,
                                        const Eigen::VectorXd& phi) {
  return Eigen::Vector3d(0, 0, p.mass_kg * p.gravity) - p.external_force - model::TotalForce(p.g, lambda, phi);
}

Eigen::VectorXd JointTorques(const GroundProblem& p, const Eigen::VectorXd& lambda, const Eigen::VectorXd& phi,
                             const Eigen::Vector3d& fc) {
  Eigen::VectorXd tau = p.tau_gravity + p.Kc * fc;
  for (int i = 0; i < p.n; ++i) {
    const size_t s = static_cast<size_t>(i);
    tau += p.K[s] * (lambda[i] * (p.g.R[s] * model::RotorGeometry::Dir(p.g.tilt_rad[i], phi[i])));
  }
  return tau;
}

double GroundCost(const GroundProblem& p, const Eigen::VectorXd& lambda, const Eigen::VectorXd& phi,
                  const Eigen::VectorXd& tau) {
  return p.weights.thrust * lambda.squaredNorm() + p.weights.torque * tau.squaredNorm() +
         p.weights.phi * (phi - p.phi_current).squaredNorm();
}

GroundCheck CheckGroundSolution(const GroundProblem& p, const Eigen::VectorXd& lambda, const Eigen::VectorXd& phi) {
  GroundCheck c;
  const Eigen::Vector3d fc = SubstitutedContactForce(p, lambda, phi);
  const auto w = model::WrenchAtCog(p.g, lambda, phi);
  c.moment_residual = (w.tail<3>() + p.p_contact_C.cross(fc) + p.external_moment - p.tau_des).norm();
  double v = 0.0;
  v = std::max(v, p.lift_margin_N - fc.z() - 1e-9);
  v = std::max(v, std::abs(fc.x()) - p.mu * fc.z());
  v = std::max(v, std::abs(fc.y()) - p.mu * fc.z());
  c.friction_ratio = fc.z() > 0 ? std::max(std::abs(fc.x()), std::abs(fc.y())) / fc.z() : INFINITY;
  const Eigen::VectorXd tau = JointTorques(p, lambda, phi, fc);
  v = std::max(v, tau.cwiseAbs().maxCoeff() - p.tau_max);
  Eigen::VectorXd lower, upper;
  VectoringRange(p, lower, upper);
  for (int i = 0; i < p.n; ++i) {
    v = std::max(v, -lambda[i]);
    v = std::max(v, lambda[i] - p.g.max_thrust_N[i]);
    if (p.vertical) {
      v = std::max(v, lower[i] - phi[i]);
      v = std::max(v, phi[i] - upper[i]);
    }
  }
  c.max_violation = std::max(0.0, v);
  return c;
}

void SetDemandedTorque(GroundProblem& p, const Eigen::Vector3d& tau_des) {
  // Both formulations carry -tau_des in their first three equality constants.
  const Eigen::Vector3d shift = p.tau_des - tau_des;
  p.eq_full.c.head<3>() += shift;
  p.eq_sub.c.head<3>() += shift;
  p.tau_des = tau_des;
}

void VectoringRange(const GroundProblem& p, Eigen::VectorXd& lower, Eigen::VectorXd& upper, double vertical_margin) {
  lower.resize(p.n);
  upper.resize(p.n);
  if (!p.vertical) {
    lower.setConstant(p.g.phi_lower);
    upper.setConstant(p.g.phi_upper);
  } else {
    if (p.vertical_lower.size() == p.n)
      lower = p.vertical_lower;
    else
      lower.setZero();
    if (p.vertical_upper.size() == p.n)
      upper = p.vertical_upper;
    else
      upper.setConstant(M_PI);
    lower.array() += vertical_margin;
    upper.array() -= vertical_margin;
  }
}

}  // namespace delta::allocation
