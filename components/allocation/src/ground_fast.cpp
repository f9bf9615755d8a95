#include <cmath>

#include "delta/allocation/ground_allocation.hpp"
#include "delta/allocation/small_qp.hpp"

#include <Eigen/Eigenvalues>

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

// Elastic mode (as in SNOPT): when the linearisation at a poor iterate is infeasible, the
// equalities and the first `n_soft` inequalities get non-negative slacks with a large l1 (plus a
// small quadratic) penalty; the QP is then always feasible and the merit step moves towards
// feasibility. Returns the step and the multipliers of the original rows.
QpResult SolveElastic(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& Aeq, const Eigen::VectorXd& beq,
                      const Eigen::MatrixXd& Ain, const Eigen::VectorXd& bin, int n_soft) {
  const int nx = static_cast<int>(H.rows()), me = static_cast<int>(Aeq.rows()), mi = static_cast<int>(Ain.rows());
  const int ns = 2 * me + n_soft, N = nx + ns;
  constexpr double kPenalty = 1e3, kCurvature = 1e-2;
  Eigen::MatrixXd He = Eigen::MatrixXd::Zero(N, N), Ae = Eigen::MatrixXd::Zero(me, N), Ai = Eigen::MatrixXd::Zero(mi + ns, N);
  Eigen::VectorXd ge = Eigen::VectorXd::Constant(N, kPenalty), bi = Eigen::VectorXd::Zero(mi + ns);
  He.topLeftCorner(nx, nx) = H;
  He.diagonal().tail(ns).setConstant(kCurvature);
  ge.head(nx) = g;
  Ae.leftCols(nx) = Aeq;
  for (int k = 0; k < me; ++k) {
    Ae(k, nx + 2 * k) = 1.0;
    Ae(k, nx + 2 * k + 1) = -1.0;
  }
  Ai.topLeftCorner(mi, nx) = Ain;
  bi.head(mi) = bin;
  for (int k = 0; k < n_soft; ++k) Ai(k, nx + 2 * me + k) = -1.0;
  for (int k = 0; k < ns; ++k) Ai(mi + k, nx + k) = -1.0;  // slacks >= 0
  QpResult e = SolveSmallQp(He, ge, Ae, beq, Ai, bi, 120);
  if (!e.ok) return e;
  QpResult r = e;
  r.x = e.x.head(nx);
  r.y_in = e.y_in.head(mi);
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
  Eigen::VectorXd lam = lambda0.cwiseMax(0.5).cwiseMin(p.g.max_thrust_N), phi = phi0.cwiseMax(phi_lo).cwiseMin(phi_hi);
  AllocationResult r;
  r.stage = Stage::kFast;
  std::vector<Eigen::Vector3d> f(static_cast<size_t>(n)), fl(static_cast<size_t>(n)), fp(static_cast<size_t>(n)), fpp(static_cast<size_t>(n));
  const int n_in = 5 + 2 * nj + 2 * n + 2 * n;
  Eigen::MatrixXd H(nx, nx), Aeq(3, nx), Ain(n_in, nx), Jt(nj, nx), Jf(5, nx);
  Eigen::VectorXd g(nx), beq(3), bin(n_in), tau(nj);
  Eigen::Matrix<double, 5, 1> fr;
  Eigen::Vector3d h;
  QpResult qp;
  auto evaluate = [&](const Eigen::VectorXd& l, const Eigen::VectorXd& ph) {
    for (int i = 0; i < n; ++i) {
      const size_t s = static_cast<size_t>(i);
      const double b = p.g.tilt_rad[i];
      fl[s] = p.g.R[s] * RotorGeometry::Dir(b, ph[i]);
      fp[s] = l[i] * (p.g.R[s] * RotorGeometry::DirDerivative(b, ph[i]));
      fpp[s] = l[i] * (p.g.R[s] * Eigen::Vector3d(0, std::sin(ph[i]) * std::cos(b), -std::cos(ph[i]) * std::cos(b)));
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
    g += 2.0 * p.weights.torque * Jt.transpose() * tau;
    H.setZero();
    for (int i = 0; i < n; ++i) {
      const size_t s = static_cast<size_t>(i);
      // Aggregate row weights on f_i: y_hat . d2f gives the curvature of every row at once.
      Eigen::Vector3d yh = -m.Lm[s].transpose() * y_eq + m.Lf[s].transpose() * y_in.head(5) +
                           m.T[s].transpose() * (y_in.segment(5, nj) - y_in.segment(5 + nj, nj) + 2.0 * p.weights.torque * tau);
      const double a = yh.dot(fl[s].isZero() ? fl[s] : Eigen::Vector3d(p.g.R[s] * RotorGeometry::DirDerivative(p.g.tilt_rad[i], phi[i])));
      const double b = yh.dot(fpp[s]);
      Eigen::Matrix2d W;
      W << 2.0 * p.weights.thrust, a, a, 2.0 * p.weights.phi + b;
      // Keep each rotor's block positive definite (eigenvalues floored), so the QP is convex.
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(W);
      const double floor = 1e-3 * (p.weights.thrust + p.weights.phi);
      const Eigen::Vector2d ev = es.eigenvalues().cwiseMax(floor);
      W = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
      H(i, i) = W(0, 0);
      H(i, n + i) = H(n + i, i) = W(0, 1);
      H(n + i, n + i) = W(1, 1);
    }
    // Positive definite blocks plus the PSD Gauss-Newton torque term: a convex QP.
    H += 2.0 * p.weights.torque * Jt.transpose() * Jt;
    qp = SolveSmallQp(H, g, Aeq, beq, Ain, bin);
    if (!qp.ok && qp.reason == "constraints are infeasible") qp = SolveElastic(H, g, Aeq, beq, Ain, bin, 5 + 2 * nj);
    if (!qp.ok) {
      r.reason = "QP failed at iteration " + std::to_string(it) + ": " + qp.reason;
      break;
    }
    const Eigen::VectorXd d = qp.x;
    // l1 merit backtracking (penalty above the largest multiplier).
    const double rho = 1.0 + 2.0 * std::max(qp.y_eq.cwiseAbs().maxCoeff(), qp.y_in.size() ? qp.y_in.maxCoeff() : 0.0);
    const double merit0 = cost(lam, phi) + rho * violation();
    double step = 1.0;
    Eigen::VectorXd lam_new, phi_new;
    for (int ls = 0; ls < 6; ++ls, step *= 0.5) {
      lam_new = (lam + step * d.head(n)).cwiseMax(0.0).cwiseMin(p.g.max_thrust_N);
      phi_new = (phi + step * d.tail(n)).cwiseMax(phi_lo).cwiseMin(phi_hi);
      evaluate(lam_new, phi_new);
      if (cost(lam_new, phi_new) + rho * violation() <= merit0 + 1e-12 * (1.0 + merit0) || ls == 5) break;
    }
    lam = lam_new;
    phi = phi_new;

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
