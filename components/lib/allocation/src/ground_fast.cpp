#include <algorithm>
#include <cmath>

#include "delta/allocation/ground_allocation.hpp"
#include "delta/allocation/small_qp.hpp"

namespace delta::allocation {

namespace {

// When the linearisation at a poor iterate is infeasible: the equalities become a quadratic
// penalty and the inequalities (friction, lift-off, joint torque; not the bounds) may keep at
// most their current violation, so that the step d = 0 is feasible and the QP always solvable,
// with no more variables than the original (an elastic QP with slacks cost 100-150 us for 3
// links, three times a whole solve). The step then reduces the equality residual as far as the
// limits allow; the penalty's implied multipliers keep the Lagrangian Hessian of the next
// iteration.
constexpr double kRelaxPenalty = 1e4;

}  // namespace

// Everything a solve needs, sized for one problem shape and kept between calls, so that a solve
// at the control rate makes no heap allocation in its iterations.
struct GroundSequentialSolver::Workspace {
  int n = -1, nj = -1;
  // rows(F) = c + G F on the stacked rotor forces F = [f_1; ...; f_n]: the moment about the
  // contact point (3 rows, = 0), the joint torques (nj) and the friction and lift-off rows (5, <= 0).
  Eigen::MatrixXd G, Jall, H, Hx, H_ladder, Htry, JtJ, AtA, Ain, Hp, no_equalities;
  Eigen::VectorXd c, F, rows, sin_b, cos_b, lam, phi, lam_new, phi_new, phi_lo, phi_hi, g, g_qp, gp, Atb, bin, b_soft,
      lower, upper, weighted_rows, y_eq, y_in;
  Eigen::Matrix3Xd fl, du, fp,
      fpp;  // unit force direction, its phi derivative, and both scaled by the thrust (fp, fpp: first and second)
  Eigen::LLT<Eigen::MatrixXd> llt, llt_try;
  QpResult qp;

  // Sizes the workspace and stacks the problem's maps; once per solve.
  void Prepare(const GroundProblem& p);
  // One SQP run from (lambda0, phi0); bit i of `held`: rotor i is held at zero thrust.
  AllocationResult Run(const GroundProblem& p, const Eigen::VectorXd& lambda0, const Eigen::VectorXd& phi0,
                       const GroundSequentialOptions& o, unsigned held);

  int RowCount() const { return 3 + nj + 5; }
  int InequalityCount() const { return 5 + 2 * nj; }  // friction, lift-off, joint torque (the bounds apart)
  void Resize(int n_rotors, int n_joints) {
    if (n_rotors == n && n_joints == nj) return;
    n = n_rotors;
    nj = n_joints;
    const int nx = 2 * n, nr = RowCount(), n_in = InequalityCount();
    G.resize(nr, 3 * n);
    Jall.resize(nr, nx);
    for (Eigen::MatrixXd* m : {&H, &Hx, &H_ladder, &Htry, &JtJ, &AtA, &Hp}) m->resize(nx, nx);
    no_equalities.resize(0, nx);
    Ain.resize(n_in, nx);
    c.resize(nr);
    rows.resize(nr);
    weighted_rows.resize(nr);
    F.resize(3 * n);
    for (Eigen::VectorXd* v : {&sin_b, &cos_b, &lam, &phi, &lam_new, &phi_new}) v->resize(n);
    for (Eigen::VectorXd* v : {&g, &g_qp, &gp, &Atb, &lower, &upper}) v->resize(nx);
    bin.resize(n_in);
    b_soft.resize(n_in);
    y_eq.resize(3);
    y_in.resize(n_in);
    for (Eigen::Matrix3Xd* m : {&fl, &du, &fp, &fpp}) m->resize(3, n);
    // Factor an identity to size the factors: LLT(size) leaves its ComputationInfo uninitialised
    // and a move-assignment of it reads that (UBSan: invalid enum load).
    const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(nx, nx);
    llt.compute(identity);
    llt_try.compute(identity);
  }
};

GroundSequentialSolver::GroundSequentialSolver() : w_(std::make_unique<Workspace>()) {}
GroundSequentialSolver::~GroundSequentialSolver() = default;
GroundSequentialSolver::GroundSequentialSolver(GroundSequentialSolver&&) noexcept = default;
GroundSequentialSolver& GroundSequentialSolver::operator=(GroundSequentialSolver&&) noexcept = default;

void GroundSequentialSolver::Workspace::Prepare(const GroundProblem& p) {
  Resize(p.n, p.n_joints);
  // The (ii) rows as maps on the rotor forces (the joint torque row solved for tau).
  for (int i = 0; i < n; ++i) {
    const auto& Le = p.eq_sub.L[static_cast<size_t>(i)];
    G.block(0, 3 * i, 3, 3) = Le.topRows(3);
    G.block(3, 3 * i, nj, 3) = -Le.bottomRows(nj);
    G.block(3 + nj, 3 * i, 5, 3) = p.ineq_sub.L[static_cast<size_t>(i)];
  }
  c << p.eq_sub.c.head(3), -p.eq_sub.c.tail(nj), p.ineq_sub.c;
  // u(phi) = [sin b, -sin phi cos b, cos phi cos b] and its derivatives from one sin/cos of phi.
  sin_b = p.g.tilt_rad.array().sin();
  cos_b = p.g.tilt_rad.array().cos();
}

// SQP on (lambda, phi) with the exact Hessian of the Lagrangian (the constraints are bilinear in
// lambda and trigonometric in phi, so their curvature is cheap), regularised per rotor to stay
// positive definite, and one Goldfarb-Idnani QP per iteration. Full steps from a warm start; an
// l1 merit backtracking guards steps from poor starts.
AllocationResult GroundSequentialSolver::Workspace::Run(const GroundProblem& p, const Eigen::VectorXd& lambda0,
                                                        const Eigen::VectorXd& phi0, const GroundSequentialOptions& o,
                                                        unsigned held) {
  Workspace& w = *this;
  Eigen::VectorXd &phi_lo = w.phi_lo, &phi_hi = w.phi_hi;
  VectoringRange(p, phi_lo, phi_hi);
  // A rotor warm-started at zero thrust has no vectoring sensitivity (d f/d phi = 0), which can
  // make the first linearisation infeasible; starting it slightly above zero avoids that.
  constexpr double kIdleLift = 0.5;
  Eigen::VectorXd &lam = w.lam, &phi = w.phi, &lam_new = w.lam_new, &phi_new = w.phi_new;
  auto is_held = [held](int i) { return (held >> i) & 1u; };
  lam = lambda0.cwiseMax(kIdleLift).cwiseMin(p.g.max_thrust_N);
  for (int i = 0; i < n; ++i) {
    if (is_held(i)) lam[i] = 0.0;
  }
  phi = phi0.cwiseMax(phi_lo).cwiseMin(phi_hi);
  bool reseeded = false;
  double merit_violation = INFINITY;
  AllocationResult r;
  r.stage = Stage::kFast;
  const auto h = w.rows.head<3>();
  const auto tau = w.rows.segment(3, nj);
  const auto fr = w.rows.tail<5>();
  const auto Aeq = w.Jall.topRows<3>();
  const auto Jt = w.Jall.middleRows(3, nj);
  Eigen::Vector3d beq;
  QpResult& qp = w.qp;
  auto evaluate = [&](const Eigen::VectorXd& l, const Eigen::VectorXd& ph) {
    for (int i = 0; i < n; ++i) {
      const size_t s = static_cast<size_t>(i);
      const double sp = std::sin(ph[i]), cp = std::cos(ph[i]), cb = w.cos_b[i];
      const Eigen::Matrix3d& R = p.g.R[s];
      w.fl.col(i) = R * Eigen::Vector3d(w.sin_b[i], -sp * cb, cp * cb);
      w.du.col(i) = R * Eigen::Vector3d(0.0, -cp * cb, -sp * cb);
      w.fp.col(i) = l[i] * w.du.col(i);
      w.fpp.col(i) = l[i] * (R * Eigen::Vector3d(0.0, sp * cb, -cp * cb));
      w.F.segment<3>(3 * i) = l[i] * w.fl.col(i);
    }
    w.rows = w.c;
    w.rows.noalias() += w.G * w.F;
  };
  auto cost = [&](const Eigen::VectorXd& l, const Eigen::VectorXd& ph) {
    return p.weights.thrust * l.squaredNorm() + p.weights.torque * tau.squaredNorm() +
           p.weights.phi * (ph - p.phi_current).squaredNorm();
  };
  auto violation = [&]() {
    return h.lpNorm<1>() + fr.cwiseMax(0.0).sum() + (tau.cwiseAbs().array() - p.tau_max).cwiseMax(0.0).sum();
  };
  w.y_eq.setZero();
  w.y_in.setZero();
  double last_cost = INFINITY;
  // The state is evaluated at (lam, phi) on entry to every iteration: here, then by the line
  // search's accepted trial (or the re-seed).
  evaluate(lam, phi);
  for (int it = 1; it <= o.max_iterations; ++it) {
    r.iterations = it;
    // Linearisation: column i of the rows' Jacobian in lambda_i, column n + i in phi_i.
    for (int i = 0; i < n; ++i) {
      w.Jall.col(i).noalias() = w.G.middleCols<3>(3 * i) * w.fl.col(i);
      w.Jall.col(n + i).noalias() = w.G.middleCols<3>(3 * i) * w.fp.col(i);
    }
    beq = -h;
    w.Ain.topRows<5>() = w.Jall.bottomRows<5>();
    w.bin.head<5>() = -fr;
    w.Ain.middleRows(5, nj) = Jt;
    w.bin.segment(5, nj) = p.tau_max - tau.array();
    w.Ain.middleRows(5 + nj, nj) = -Jt;
    w.bin.segment(5 + nj, nj) = p.tau_max + tau.array();
    // Thrust and vectoring limits as bounds on the step.
    w.lower << -lam, phi_lo - phi;
    w.upper << p.g.max_thrust_N - lam, phi_hi - phi;
    for (int i = 0; i < n; ++i) {
      if (is_held(i)) w.upper[i] = w.lower[i];
    }
    // Gradient and Hessian of the Lagrangian (multipliers of the previous QP).
    w.g.head(n) = 2.0 * p.weights.thrust * lam;
    w.g.tail(n) = 2.0 * p.weights.phi * (phi - p.phi_current);
    w.g.noalias() += 2.0 * p.weights.torque * Jt.transpose() * tau;
    // Row weights of the Lagrangian's constraint terms: (weighted_rows . G_i) d2f_i gives the
    // curvature of every row at once.
    w.weighted_rows << -w.y_eq, w.y_in.segment(5, nj) - w.y_in.segment(5 + nj, nj) + 2.0 * p.weights.torque * tau,
        w.y_in.head<5>();
    // Positive definite blocks plus the PSD Gauss-Newton torque term: a convex QP (H); the same
    // with the exact blocks (Hx).
    w.JtJ.noalias() = Jt.transpose().lazyProduct(Jt);
    w.AtA.noalias() = Aeq.transpose().lazyProduct(Aeq);
    w.H = 2.0 * p.weights.torque * w.JtJ;
    w.Hx = w.H;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d yh = w.G.middleCols<3>(3 * i).transpose() * w.weighted_rows;
      const double a = yh.dot(w.du.col(i));
      const double b = yh.dot(w.fpp.col(i));
      // Keep each rotor's block positive definite, so the QP is convex: floor the diagonal, then
      // shrink only the thrust-vectoring coupling. Flooring the eigenvalues instead inflated the
      // vectoring curvature of a rotor idling at zero thrust (whose coupling stays large), and
      // its angle then crept to the optimum in 25 linearly converging steps.
      const double floor = 1e-3 * (p.weights.thrust + p.weights.phi);
      const double w11 = std::max(2.0 * p.weights.thrust, floor), w22 = std::max(2.0 * p.weights.phi + b, floor);
      const double limit = 0.9 * std::sqrt(w11 * w22);
      w.H(i, i) += w11;
      w.H(i, n + i) += std::clamp(a, -limit, limit);
      w.H(n + i, i) += std::clamp(a, -limit, limit);
      w.H(n + i, n + i) += w22;
      w.Hx(i, i) += 2.0 * p.weights.thrust;
      w.Hx(i, n + i) += a;
      w.Hx(n + i, i) += a;
      w.Hx(n + i, n + i) += 2.0 * p.weights.phi + b;
    }
    // Better: the exact Lagrangian Hessian, made positive definite by an augmented-Lagrangian
    // term rho Aeq'Aeq that changes nothing on the equality-feasible set, so the QP step is the
    // exact Newton step whenever the Hessian reduced to the equalities' null space is positive
    // definite (then superlinear convergence, also for a rotor near zero thrust).
    // The smallest rho of the ladder that works is used; Aeq'Aeq is PSD, so if the largest fails
    // all do, and testing it first saves the other three factorisations (the exact Hessian stays
    // indefinite in 62 % of the iterations at 7 links, 35 % at 3).
    w.Atb.noalias() = Aeq.transpose() * beq;
    const Eigen::LLT<Eigen::MatrixXd>* factor = nullptr;
    constexpr double kRhoLadder[] = {0.0, 10.0, 100.0, 1000.0};
    w.H_ladder = w.Hx + kRhoLadder[3] * w.AtA;
    if (w.llt.compute(w.H_ladder).info() == Eigen::Success) {
      // The smaller ones are tried in a second factor, so that rho = 1000's stays when none works.
      factor = &w.llt;
      double rho = kRhoLadder[3];
      for (double smaller : {kRhoLadder[0], kRhoLadder[1], kRhoLadder[2]}) {
        w.Htry = w.Hx + smaller * w.AtA;
        if (w.llt_try.compute(w.Htry).info() == Eigen::Success) {
          rho = smaller;
          factor = &w.llt_try;
          break;
        }
      }
      w.H = factor == &w.llt ? w.H_ladder : w.Htry;
      w.g_qp = w.g - rho * w.Atb;
    } else {
      w.g_qp = w.g;
      if (w.llt.compute(w.H).info() == Eigen::Success) factor = &w.llt;
    }
    if (factor) {
      SolveSmallQpFactored(factor->matrixLLT(), w.g_qp, Aeq, beq, w.Ain, w.bin, w.lower, w.upper, qp);
    } else {
      qp.ok = false;
      qp.reason = "convexified Hessian is not positive definite";
    }
    const bool linearisation_feasible = qp.ok;
    // Infeasible or numerically degenerate linearisation: the relaxed QP (d = 0 is feasible).
    if (!qp.ok) {
      w.Hp = w.H + kRelaxPenalty * w.AtA;
      w.gp = w.g_qp - kRelaxPenalty * w.Atb;
      w.b_soft = w.bin.cwiseMax(0.0);
      if (w.llt.compute(w.Hp).info() == Eigen::Success) {
        SolveSmallQpFactored(w.llt.matrixLLT(), w.gp, w.no_equalities, Eigen::VectorXd(), w.Ain, w.b_soft, w.lower,
                             w.upper, qp);
        if (qp.ok) qp.y_eq = kRelaxPenalty * (beq - Aeq * qp.x);
      } else {
        qp.reason = "relaxed Hessian is not positive definite";
      }
    }
    if (!qp.ok) {
      r.reason = "QP failed at iteration " + std::to_string(it) + ": " + qp.reason;
      break;
    }
    const Eigen::VectorXd& d = qp.x;
    // l1 merit backtracking (penalty above the largest multiplier).
    const double rho = 0.1 + 1.1 * std::max({qp.y_eq.cwiseAbs().maxCoeff(), qp.y_in.maxCoeff(), qp.y_lower.maxCoeff(),
                                             qp.y_upper.maxCoeff()});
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
      for (int i = 0; i < n; ++i) {
        if (!is_held(i)) lam[i] = std::max(lam[i], kIdleLift);
      }
      reseeded = true;
      evaluate(lam, phi);
      merit_violation = violation();
    }

    w.y_eq = qp.y_eq;
    w.y_in = qp.y_in;
    // Converged when the constraints hold and the cost no longer moves (near a rotor at zero
    // thrust the SQP converges only linearly, so a step-size test would waste iterations).
    const double c_now = cost(lam, phi);
    if (violation() < 1e-9 &&
        (step * d.norm() < 1e-7 * (1.0 + lam.norm()) || std::abs(c_now - last_cost) < 1e-9 * (1.0 + c_now)))
      break;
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

// A run that does not converge is mostly one where a rotor fades towards zero thrust while its
// angle still moves: the SQP then converges only linearly, or stalls at an infeasible point, on
// a path that the warm start chose. Those rotors are then held at zero thrust for a second run
// from the same start; its result stands only if it is a KKT point of the whole problem, i.e.
// the held thrusts' bound multipliers say that no held rotor would lower the cost by thrusting.
// If one would, that feasible result starts a third run on the whole problem. At most three runs
// of max_iterations each: about 1 trial in 1000 of Appendix A's at 5-6 links needs them.
AllocationResult GroundSequentialSolver::Solve(const GroundProblem& p, const Eigen::VectorXd& lambda0,
                                               const Eigen::VectorXd& phi0, const GroundSequentialOptions& o) {
  Workspace& w = *w_;
  w.Prepare(p);
  AllocationResult first = w.Run(p, lambda0, phi0, o, 0u);
  if (first.ok) return first;
  constexpr double kHoldBelowN = 1.0;  // the message below quotes it
  unsigned held = 0;
  for (int i = 0; i < p.n; ++i) {
    if (first.lambda[i] < kHoldBelowN) held |= 1u << i;
  }
  if (held == 0) return first;
  AllocationResult second = w.Run(p, lambda0, phi0, o, held);
  second.iterations += first.iterations;
  if (!second.ok) {
    first.iterations = second.iterations;
    first.reason += "; again with the rotors under 1 N held idle: " + second.reason;
    return first;
  }
  const QpResult& qp = w.qp;
  const double scale =
      1.0 + std::max({qp.y_eq.cwiseAbs().maxCoeff(), qp.y_in.maxCoeff(), qp.y_lower.maxCoeff(), qp.y_upper.maxCoeff()});
  for (int i = 0; i < p.n; ++i) {
    if (((held >> i) & 1u) && qp.y_upper[i] - qp.y_lower[i] > 1e-6 * scale) {
      // Not optimal, but feasible: a start from which the whole problem may converge.
      AllocationResult third = w.Run(p, second.lambda, second.phi, o, 0u);
      third.iterations += second.iterations;
      if (third.ok) return third;
      first.iterations = third.iterations;
      first.reason += "; held idle, rotor " + std::to_string(i) +
                      " would lower the cost by thrusting, and from there: " + third.reason;
      return first;
    }
  }
  return second;
}

AllocationResult SolveGroundSequential(const GroundProblem& p, const Eigen::VectorXd& lambda0,
                                       const Eigen::VectorXd& phi0, const GroundSequentialOptions& o) {
  GroundSequentialSolver solver;
  return solver.Solve(p, lambda0, phi0, o);
}

}  // namespace delta::allocation
