#include <algorithm>
#include <cmath>

#include "delta/allocation/ground_allocation.hpp"
#include "delta/allocation/small_qp.hpp"

#include <Eigen/Cholesky>

namespace delta::alloc {

namespace {

// Rows of the (ii) formulation as maps on rotor forces, split out of the problem's blocks.
struct FastMaps {
  std::vector<Eigen::Matrix3d> Lm;      // moment about the contact point
  std::vector<Eigen::MatrixXd> T;       // joint torque: tau = sum T_i f_i + t0
  std::vector<Eigen::Matrix<double, 5, 3>> Lf;  // friction and lift-off rows
  Eigen::Vector3d cm;
  Eigen::VectorXd t0;
  Eigen::Matrix<double, 5, 1> cf;
};

FastMaps Split(const GroundProblem& p) {
  FastMaps m;
  const int nj = p.n_joints;
  for (int i = 0; i < p.n; ++i) {
    const auto& L = p.eq_sub.L[static_cast<size_t>(i)];
    m.Lm.push_back(L.topRows(3));
    m.T.push_back(-L.bottomRows(nj));
    m.Lf.push_back(p.ineq_sub.L[static_cast<size_t>(i)]);
  }
  m.cm = p.eq_sub.c.head(3);
  m.t0 = -p.eq_sub.c.tail(nj);
  m.cf = p.ineq_sub.c;
  return m;
}

// When the linearisation at a poor iterate is infeasible: the equalities become a quadratic
// penalty and the first `n_soft` inequalities (friction, lift-off, joint torque) may keep at
// most their current violation, so that the step d = 0 is feasible and the QP always solvable,
// with no more variables than the original (an elastic QP with slacks cost 100-150 us for 3
// links, three times a whole solve). The step then reduces the equality residual as far as the
// limits allow; the penalty's implied multipliers keep the Lagrangian Hessian of the next
// iteration.
QpResult SolveRelaxed(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& Aeq, const Eigen::VectorXd& beq,
                      const Eigen::MatrixXd& Ain, const Eigen::VectorXd& bin, int n_soft) {
  constexpr double kPenalty = 1e4;
  const Eigen::MatrixXd Hp = H + kPenalty * Aeq.transpose() * Aeq;
  const Eigen::VectorXd gp = g - kPenalty * Aeq.transpose() * beq;
  Eigen::VectorXd b = bin;
  b.head(n_soft) = b.head(n_soft).cwiseMax(0.0);
  QpResult r = SolveSmallQp(Hp, gp, Eigen::MatrixXd(0, H.rows()), Eigen::VectorXd(0), Ain, b);
  if (r.ok) r.y_eq = kPenalty * (beq - Aeq * r.x);
  return r;
}

}  // namespace

// SQP on (lambda, phi) with the exact Hessian of the Lagrangian (the constraints are bilinear in
// lambda and trigonometric in phi, so their curvature is cheap), regularised per rotor to stay
// positive definite, and one Goldfarb-Idnani QP per iteration. Full steps from a warm start; an
// l1 merit backtracking guards steps from poor starts.
AllocationResult SolveGroundSequential(const GroundProblem& p, const Eigen::VectorXd& lambda0, const Eigen::VectorXd& phi0,
                                       const GroundSequentialOptions& o) {
  const int n = p.n, nj = p.n_joints, nx = 2 * n;
  const FastMaps m = Split(p);
  const double phi_lo = p.vertical ? 0.0 : p.g.phi_lower, phi_hi = p.vertical ? M_PI : p.g.phi_upper;
  // A rotor warm-started at zero thrust has no vectoring sensitivity (d f/d phi = 0), which can
  // make the first linearisation infeasible; starting it slightly above zero avoids that.
  constexpr double kIdleLift = 0.5;
  Eigen::VectorXd lam = lambda0.cwiseMax(kIdleLift).cwiseMin(p.g.max_thrust_N), phi = phi0.cwiseMax(phi_lo).cwiseMin(phi_hi);
  bool reseeded = false;
  double merit_violation = INFINITY;
  AllocationResult r;
  r.stage = Stage::kFast;
  std::vector<Eigen::Vector3d> f(static_cast<size_t>(n)), fl(static_cast<size_t>(n)), fp(static_cast<size_t>(n)), fpp(static_cast<size_t>(n));
  const int n_in = 5 + 2 * nj + 2 * n + 2 * n;
  Eigen::MatrixXd H(nx, nx), Hexact(nx, nx), Hx(nx, nx), Hexact_try(nx, nx), JtJ(nx, nx), AtA(nx, nx), Aeq(3, nx), Ain(n_in, nx), Jt(nj, nx), Jf(5, nx);
  Eigen::LLT<Eigen::MatrixXd> pd_check(nx);
  Eigen::VectorXd lam_new, phi_new;
  Eigen::VectorXd g(nx), g_qp(nx), beq(3), bin(n_in), tau(nj);
  Eigen::Matrix<double, 5, 1> fr;
  Eigen::Vector3d h;
  QpResult qp;
  // u(phi) = [sin b, -sin phi cos b, cos phi cos b] and its derivatives from one sin/cos of phi.
  Eigen::VectorXd sin_b(n), cos_b(n);
  for (int i = 0; i < n; ++i) {
    sin_b[i] = std::sin(p.g.tilt_rad[i]);
    cos_b[i] = std::cos(p.g.tilt_rad[i]);
  }
  std::vector<Eigen::Vector3d> du(static_cast<size_t>(n));  // d u / d phi in {C}
  auto evaluate = [&](const Eigen::VectorXd& l, const Eigen::VectorXd& ph) {
    for (int i = 0; i < n; ++i) {
      const size_t s = static_cast<size_t>(i);
      const double sp = std::sin(ph[i]), cp = std::cos(ph[i]);
      const Eigen::Matrix3d& R = p.g.R[s];
      fl[s] = R * Eigen::Vector3d(sin_b[i], -sp * cos_b[i], cp * cos_b[i]);
      du[s] = R * Eigen::Vector3d(0.0, -cp * cos_b[i], -sp * cos_b[i]);
      fp[s] = l[i] * du[s];
      fpp[s] = l[i] * (R * Eigen::Vector3d(0.0, sp * cos_b[i], -cp * cos_b[i]));
      f[s] = l[i] * fl[s];
    }
    h = m.cm;
    tau = m.t0;
    fr = m.cf;
    for (int i = 0; i < n; ++i) {
      const size_t s = static_cast<size_t>(i);
      h += m.Lm[s] * f[s];
      tau += m.T[s] * f[s];
      fr += m.Lf[s] * f[s];
    }
  };
  auto cost = [&](const Eigen::VectorXd& l, const Eigen::VectorXd& ph) {
    return p.weights.thrust * l.squaredNorm() + p.weights.torque * tau.squaredNorm() + p.weights.phi * (ph - p.phi_current).squaredNorm();
  };
  auto violation = [&]() {
    double v = h.lpNorm<1>();
    for (int k = 0; k < 5; ++k) v += std::max(0.0, fr[k]);
    for (int j = 0; j < nj; ++j) v += std::max(0.0, std::abs(tau[j]) - p.tau_max);
    return v;
  };
  Eigen::VectorXd y_eq = Eigen::VectorXd::Zero(3), y_in = Eigen::VectorXd::Zero(n_in);
  double last_cost = INFINITY;
  for (int it = 1; it <= o.max_iterations; ++it) {
    r.iterations = it;
    evaluate(lam, phi);
    // Linearisation.
    for (int i = 0; i < n; ++i) {
      const size_t s = static_cast<size_t>(i);
      Aeq.col(i) = m.Lm[s] * fl[s];
      Aeq.col(n + i) = m.Lm[s] * fp[s];
      Jt.col(i) = m.T[s] * fl[s];
      Jt.col(n + i) = m.T[s] * fp[s];
      Jf.col(i) = m.Lf[s] * fl[s];
      Jf.col(n + i) = m.Lf[s] * fp[s];
    }
    beq = -h;
    Ain.setZero();
    Ain.topRows(5) = Jf;
    bin.head(5) = -fr;
    Ain.middleRows(5, nj) = Jt;
    bin.segment(5, nj) = Eigen::VectorXd::Constant(nj, p.tau_max) - tau;
    Ain.middleRows(5 + nj, nj) = -Jt;
    bin.segment(5 + nj, nj) = Eigen::VectorXd::Constant(nj, p.tau_max) + tau;
    int row = 5 + 2 * nj;
    for (int i = 0; i < n; ++i) {
      Ain(row, i) = -1.0;
      bin[row++] = lam[i];
      Ain(row, i) = 1.0;
      bin[row++] = p.g.max_thrust_N[i] - lam[i];
      Ain(row, n + i) = -1.0;
      bin[row++] = phi[i] - phi_lo;
      Ain(row, n + i) = 1.0;
      bin[row++] = phi_hi - phi[i];
    }
    // Gradient and Hessian of the Lagrangian (multipliers of the previous QP).
    g.head(n) = 2.0 * p.weights.thrust * lam;
    g.tail(n) = 2.0 * p.weights.phi * (phi - p.phi_current);
    g.noalias() += 2.0 * p.weights.torque * Jt.transpose() * tau;
    H.setZero();
    Hexact.setZero();
    for (int i = 0; i < n; ++i) {
      const size_t s = static_cast<size_t>(i);
      // Aggregate row weights on f_i: y_hat . d2f gives the curvature of every row at once.
      Eigen::Vector3d yh = -m.Lm[s].transpose() * y_eq + m.Lf[s].transpose() * y_in.head(5) +
                           m.T[s].transpose() * (y_in.segment(5, nj) - y_in.segment(5 + nj, nj) + 2.0 * p.weights.torque * tau);
      const double a = yh.dot(du[s]);
      const double b = yh.dot(fpp[s]);
      // Keep each rotor's block positive definite, so the QP is convex: floor the diagonal, then
      // shrink only the thrust-vectoring coupling. Flooring the eigenvalues instead inflated the
      // vectoring curvature of a rotor idling at zero thrust (whose coupling stays large), and
      // its angle then crept to the optimum in 25 linearly converging steps.
      const double floor = 1e-3 * (p.weights.thrust + p.weights.phi);
      const double w11 = std::max(2.0 * p.weights.thrust, floor), w22 = std::max(2.0 * p.weights.phi + b, floor);
      const double limit = 0.9 * std::sqrt(w11 * w22);
      H(i, i) = w11;
      H(i, n + i) = H(n + i, i) = std::clamp(a, -limit, limit);
      H(n + i, n + i) = w22;
      Hexact(i, i) = 2.0 * p.weights.thrust;
      Hexact(i, n + i) = Hexact(n + i, i) = a;
      Hexact(n + i, n + i) = 2.0 * p.weights.phi + b;
    }
    // Positive definite blocks plus the PSD Gauss-Newton torque term: a convex QP.
    JtJ.noalias() = Jt.transpose().lazyProduct(Jt);
    AtA.noalias() = Aeq.transpose().lazyProduct(Aeq);
    H += 2.0 * p.weights.torque * JtJ;
    // Better: the exact Lagrangian Hessian, made positive definite by an augmented-Lagrangian
    // term rho Aeq'Aeq that changes nothing on the equality-feasible set, so the QP step is the
    // exact Newton step whenever the Hessian reduced to the equalities' null space is positive
    // definite (then superlinear convergence, also for a rotor near zero thrust).
    Hx = Hexact + 2.0 * p.weights.torque * JtJ;
    bool exact = false;
    for (double rho : {0.0, 10.0, 100.0, 1000.0}) {
      Hexact_try = Hx + rho * AtA;
      if (pd_check.compute(Hexact_try).info() == Eigen::Success) {
        H = Hexact_try;
        g_qp = g - rho * Aeq.transpose() * beq;
        exact = true;
        break;
      }
    }
    if (!exact) g_qp = g;
    qp = exact ? SolveSmallQp(pd_check, g_qp, Aeq, beq, Ain, bin) : SolveSmallQp(H, g_qp, Aeq, beq, Ain, bin);
    const bool linearisation_feasible = qp.ok;
    // Infeasible or numerically degenerate linearisation: the relaxed QP (d = 0 is feasible).
    if (!qp.ok) qp = SolveRelaxed(H, g_qp, Aeq, beq, Ain, bin, 5 + 2 * nj);
    if (!qp.ok) {
      r.reason = "QP failed at iteration " + std::to_string(it) + ": " + qp.reason;
      break;
    }
    const Eigen::VectorXd& d = qp.x;
    // l1 merit backtracking (penalty above the largest multiplier).
    const double rho = 0.1 + 1.1 * std::max(qp.y_eq.cwiseAbs().maxCoeff(), qp.y_in.size() ? qp.y_in.maxCoeff() : 0.0);
    const double merit0 = cost(lam, phi) + rho * violation();
    double step = 1.0;
    for (int ls = 0; ls < 6; ++ls, step *= 0.5) {
      lam_new = (lam + step * d.head(n)).cwiseMax(0.0).cwiseMin(p.g.max_thrust_N);
      phi_new = (phi + step * d.tail(n)).cwiseMax(phi_lo).cwiseMin(phi_hi);
      evaluate(lam_new, phi_new);
      if (cost(lam_new, phi_new) + rho * violation() <= merit0 + 1e-12 * (1.0 + merit0) || ls == 5) break;
    }
    const double violation_before = merit_violation;
    lam = lam_new;
    phi = phi_new;
    merit_violation = violation();
    if (!linearisation_feasible && merit_violation > 0.99 * violation_before && !reseeded) {
      // Stalled on an infeasible linearisation: rotors at zero thrust have no vectoring
      // sensitivity (d f / d phi = 0), so no step can use them (two idle rotors held a 2e-3 Nm
      // residual for 40 iterations). Lift them once, as at the start, and linearise again.
      for (int i = 0; i < n; ++i) lam[i] = std::max(lam[i], kIdleLift);
      reseeded = true;
      evaluate(lam, phi);
      merit_violation = violation();
    }

    y_eq = qp.y_eq;
    y_in = qp.y_in;
    // Converged when the constraints hold and the cost no longer moves (near a rotor at zero
    // thrust the SQP converges only linearly, so a step-size test would waste iterations).
    const double c_now = cost(lam, phi);
    if (violation() < 1e-9 && (step * d.norm() < 1e-7 * (1.0 + lam.norm()) || std::abs(c_now - last_cost) < 1e-9 * (1.0 + c_now))) break;
    last_cost = c_now;
  }
  r.lambda = lam;
  r.phi = phi;
  r.contact_force = SubstitutedContactForce(p, r.lambda, r.phi);
  r.tau_joint = JointTorques(p, r.lambda, r.phi, r.contact_force);
  const GroundCheck c = CheckGroundSolution(p, r.lambda, r.phi);
  r.residual = c.moment_residual;
  r.max_violation = c.max_violation;
  for (int i = 0; i < n; ++i) {
    if (r.lambda[i] >= p.g.max_thrust_N[i] - 1e-9) r.saturated_mask |= 1u << i;
  }
  if (r.reason.empty() && (c.moment_residual > o.tolerance || c.max_violation > o.tolerance || !r.lambda.allFinite())) {
    r.reason = "fast solve did not converge in " + std::to_string(r.iterations) + " iterations: moment residual " +
               std::to_string(c.moment_residual) + " Nm, violation " + std::to_string(c.max_violation);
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
