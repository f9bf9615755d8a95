#include <cmath>

#include "delta/allocation/ground_allocation.hpp"
#include "delta/allocation/small_qp.hpp"

namespace delta::alloc {

AllocationResult SolveGroundSequential(const GroundProblem& p, const Eigen::VectorXd& lambda0, const Eigen::VectorXd& phi0,
                                       const GroundSequentialOptions& o) {
  const int n = p.n, nj = p.n_joints, nv = 2 * n;
  AllocationResult r;
  r.stage = Stage::kFast;
  Eigen::VectorXd v(nv);
  for (int i = 0; i < n; ++i) {
    const double rho = std::max(lambda0[i], 0.5) * std::cos(p.g.tilt_rad[i]);
    v[2 * i] = -rho * std::sin(phi0[i]);
    v[2 * i + 1] = rho * std::cos(phi0[i]);
  }
  const ConstraintBlock& eq = p.eq_sub;      // rows 0..2 moment about c0, 3.. joint equation
  const ConstraintBlock& fr = p.ineq_sub;    // friction and lift-off on the implied contact force
  const int n_in = 5 + 2 * nj + n + (p.vertical ? n : 0);
  Eigen::MatrixXd H(nv, nv), Aeq(3, nv), Ain(n_in, nv), T(nj, nv), F(3, 2);
  Eigen::VectorXd g(nv), beq(3), bin(n_in), t0(nj);
  std::vector<Eigen::Matrix<double, 3, 2>> Fi(static_cast<size_t>(n));
  QpResult qp;
  double last_step = INFINITY;
  for (int it = 1; it <= o.max_iterations; ++it) {
    r.iterations = it;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector2d nb(v[2 * i], v[2 * i + 1]);
      const double norm = nb.norm();
      nb = norm > 1e-9 ? Eigen::Vector2d(nb / norm) : Eigen::Vector2d(0.0, 1.0);
      Eigen::Matrix<double, 3, 2> B;
      B << std::tan(p.g.tilt_rad[i]) * nb.transpose(), 1, 0, 0, 1;
      Fi[static_cast<size_t>(i)] = p.g.R[static_cast<size_t>(i)] * B;
    }
    Aeq.setZero();
    Ain.setZero();
    T.setZero();
    for (int i = 0; i < n; ++i) {
      const auto& Fb = Fi[static_cast<size_t>(i)];
      Aeq.middleCols(2 * i, 2) = eq.L[static_cast<size_t>(i)].topRows(3) * Fb;
      T.middleCols(2 * i, 2) = -eq.L[static_cast<size_t>(i)].bottomRows(nj) * Fb;
      Ain.block(0, 2 * i, 5, 2) = fr.L[static_cast<size_t>(i)] * Fb;
    }
    beq = -eq.c.head(3);
    t0 = -eq.c.tail(nj);
    bin.head(5) = -fr.c;
    Ain.block(5, 0, nj, nv) = T;
    bin.segment(5, nj) = Eigen::VectorXd::Constant(nj, p.tau_max) - t0;
    Ain.block(5 + nj, 0, nj, nv) = -T;
    bin.segment(5 + nj, nj) = Eigen::VectorXd::Constant(nj, p.tau_max) + t0;
    int row = 5 + 2 * nj;
    for (int i = 0; i < n; ++i, ++row) {
      Eigen::Vector2d nb(v[2 * i], v[2 * i + 1]);
      nb = nb.norm() > 1e-9 ? Eigen::Vector2d(nb.normalized()) : Eigen::Vector2d(0.0, 1.0);
      Ain.block(row, 2 * i, 1, 2) = nb.transpose();
      bin[row] = p.g.max_thrust_N[i] * std::cos(p.g.tilt_rad[i]);
    }
    if (p.vertical) {
      for (int i = 0; i < n; ++i, ++row) {
        Ain(row, 2 * i) = 1.0;  // -lambda cos(b) sin(phi) <= 0  <=>  0 <= phi <= pi
        bin[row] = 0.0;
      }
    }
    // Cost: thrust term exact in v; torque term through T; vectoring change linearised.
    H.setZero();
    g.setZero();
    for (int i = 0; i < n; ++i) {
      const double c2 = std::pow(std::cos(p.g.tilt_rad[i]), 2);
      H(2 * i, 2 * i) = H(2 * i + 1, 2 * i + 1) = 2.0 * p.weights.thrust / c2;
    }
    H += 2.0 * p.weights.torque * T.transpose() * T;
    g += 2.0 * p.weights.torque * T.transpose() * t0;
    for (int i = 0; i < n; ++i) {
      const double a = v[2 * i], b = v[2 * i + 1], rho2 = a * a + b * b;
      // Below ~0.1 N the direction of a rotor is ill-defined (and the linearised penalty's
      // curvature grows as 1/rho^2): its vectoring angle is then simply held, not optimised.
      if (rho2 < 1e-2) continue;
      const Eigen::Vector2d grad(-b / rho2, a / rho2);  // of atan2(-a, b)
      const double phi_bar = std::atan2(-a, b);
      const double ref = p.vertical ? p.phi_current[i] : Unwrap(p.phi_current[i], phi_bar);
      const double offset = phi_bar - grad.dot(Eigen::Vector2d(a, b)) - ref;
      H.block<2, 2>(2 * i, 2 * i) += 2.0 * p.weights.phi * grad * grad.transpose();
      g.segment<2>(2 * i) += 2.0 * p.weights.phi * grad * offset;
    }
    qp = SolveSmallQp(H, g, Aeq, beq, Ain, bin);
    if (!qp.ok) {
      r.reason = "QP failed at iteration " + std::to_string(it) + ": " + qp.reason;
      break;
    }
    const double step = (qp.x - v).norm();
    // Rotors near zero thrust flip their linearisation direction between iterates; halving the
    // step when it stops shrinking turns that oscillation into convergence.
    const double alpha = step > 0.7 * last_step ? 0.5 : 1.0;
    last_step = step;
    v += alpha * (qp.x - v);
    if (step < 1e-10 * (1.0 + v.norm())) break;
  }
  r.lambda.resize(n);
  r.phi.resize(n);
  for (int i = 0; i < n; ++i) {
    r.lambda[i] = std::hypot(v[2 * i], v[2 * i + 1]) / std::cos(p.g.tilt_rad[i]);
    // A rotor at (numerically) zero thrust has no direction: keep its gimbal where it is.
    if (std::hypot(v[2 * i], v[2 * i + 1]) < 1e-9) {
      r.lambda[i] = 0.0;
      r.phi[i] = p.vertical ? std::clamp(phi0[i], 0.0, M_PI) : phi0[i];
      continue;
    }
    // In the vertical state v_i0 <= 0 holds up to the QP tolerance; a rounding-level positive
    // value must not flip the angle from pi to -pi.
    const double sin_part = p.vertical ? (-v[2 * i] > 0.0 ? -v[2 * i] : 0.0) : -v[2 * i];  // never -0.0
    const double phi = std::atan2(sin_part, v[2 * i + 1]);
    r.phi[i] = p.vertical ? phi : Unwrap(phi, phi0[i]);
  }
  r.contact_force = SubstitutedContactForce(p, r.lambda, r.phi);
  r.tau_joint = JointTorques(p, r.lambda, r.phi, r.contact_force);
  const GroundCheck c = CheckGroundSolution(p, r.lambda, r.phi);
  r.residual = c.moment_residual;
  r.max_violation = c.max_violation;
  for (int i = 0; i < n; ++i) {
    if (r.lambda[i] >= p.g.max_thrust_N[i] - 1e-9) r.saturated_mask |= 1u << i;
  }
  if (r.reason.empty() && (c.moment_residual > o.tolerance || c.max_violation > o.tolerance || !r.lambda.allFinite())) {
    r.reason = "sequential solve did not converge: moment residual " + std::to_string(c.moment_residual) + " Nm, violation " +
               std::to_string(c.max_violation);
  }
  r.ok = r.reason.empty();
  return r;
}

GroundAllocator::GroundAllocator(int n) : slsqp_(n, GroundFormulation::kSubstitutedContactForce) {}

AllocationResult GroundAllocator::Solve(const GroundProblem& p, const Eigen::VectorXd& lambda0, const Eigen::VectorXd& phi0) {
  AllocationResult fast = SolveGroundSequential(p, lambda0, phi0);
  if (fast.ok) {
    last_good_ = fast;
    return fast;
  }
  AllocationResult sq = slsqp_.Solve(p, lambda0, phi0);
  if (sq.ok) {
    sq.reason = "fast stage failed: " + fast.reason;
    last_good_ = sq;
    return sq;
  }
  AllocationResult r = last_good_ ? *last_good_ : (sq.lambda.allFinite() && sq.phi.allFinite() ? sq : fast);
  for (int i = 0; i < p.n; ++i) {
    if (!std::isfinite(r.lambda[i])) r.lambda[i] = 0.0;
    if (!std::isfinite(r.phi[i])) r.phi[i] = phi0[i];
  }
  r.stage = Stage::kLastGood;
  r.ok = false;
  r.infeasible = sq.infeasible;
  r.reason = "fast: " + fast.reason + "; " + sq.reason + (last_good_ ? "; holding the last good command" : "; no good command yet");
  return r;
}

}  // namespace delta::alloc
