#include <cmath>

#include <nlopt.hpp>

#include "delta/allocation/ground_allocation.hpp"

namespace delta::allocation {

struct GroundSlsqp::Impl {
  Impl(int n, GroundFormulation f) : n(n), form(f) {}
  int n;
  GroundFormulation form;
  const GroundProblem* p = nullptr;
  int evaluations = 0;
  int nv = 0, nj = 0;
  // Per-evaluation rotor forces and their derivatives, reused by both constraint callbacks.
  std::vector<Eigen::Vector3d> f, df_dl, df_dp;

  bool full() const { return form == GroundFormulation::kFullContactForce; }
  const ConstraintBlock& Eq() const { return full() ? p->eq_full : p->eq_sub; }
  const ConstraintBlock& Ineq() const { return full() ? p->ineq_full : p->ineq_sub; }

  void Forces(const double* x) {
    for (int i = 0; i < n; ++i) {
      const size_t s = static_cast<size_t>(i);
      const double lam = x[i], phi = x[n + i];
      df_dl[s] = p->g.R[s] * model::RotorGeometry::Dir(p->g.tilt_rad[i], phi);
      df_dp[s] = lam * (p->g.R[s] * model::RotorGeometry::DirDerivative(p->g.tilt_rad[i], phi));
      f[s] = lam * df_dl[s];
    }
  }

  void Evaluate(const ConstraintBlock& b, unsigned m, double* result, const double* x, double* grad) {
    Forces(x);
    Eigen::Map<Eigen::VectorXd> r(result, m);
    r = b.c;
    for (int i = 0; i < n; ++i) r += b.L[static_cast<size_t>(i)] * f[static_cast<size_t>(i)];
    const int tau0 = 2 * n, fc0 = 2 * n + nj;
    if (b.Ltau.cols()) r += b.Ltau * Eigen::Map<const Eigen::VectorXd>(x + tau0, nj);
    if (b.Lfc.cols()) r += b.Lfc * Eigen::Map<const Eigen::Vector3d>(x + fc0);
    if (!grad) return;
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> G(grad, m, nv);
    G.setZero();
    for (int i = 0; i < n; ++i) {
      const size_t s = static_cast<size_t>(i);
      G.col(i) = b.L[s] * df_dl[s];
      G.col(n + i) = b.L[s] * df_dp[s];
    }
    if (b.Ltau.cols()) G.block(0, tau0, m, nj) = b.Ltau;
    if (b.Lfc.cols()) G.block(0, fc0, m, 3) = b.Lfc;
  }

  static double Cost(unsigned nv, const double* x, double* grad, void* data) {
    auto* s = static_cast<Impl*>(data);
    ++s->evaluations;
    const auto& w = s->p->weights;
    double c = 0.0;
    for (int i = 0; i < s->n; ++i) {
      const double dphi = x[s->n + i] - s->p->phi_current[i];
      c += w.thrust * x[i] * x[i] + w.phi * dphi * dphi;
      if (grad) {
        grad[i] = 2.0 * w.thrust * x[i];
        grad[s->n + i] = 2.0 * w.phi * dphi;
      }
    }
    for (int j = 0; j < s->nj; ++j) {
      const double t = x[2 * s->n + j];
      c += w.torque * t * t;
      if (grad) grad[2 * s->n + j] = 2.0 * w.torque * t;
    }
    if (grad) {
      for (unsigned k = static_cast<unsigned>(2 * s->n + s->nj); k < nv; ++k) grad[k] = 0.0;
    }
    return c;
  }
  static void EqCb(unsigned m, double* r, unsigned, const double* x, double* g, void* d) {
    auto* s = static_cast<Impl*>(d);
    s->Evaluate(s->Eq(), m, r, x, g);
  }
  static void IneqCb(unsigned m, double* r, unsigned, const double* x, double* g, void* d) {
    auto* s = static_cast<Impl*>(d);
    s->Evaluate(s->Ineq(), m, r, x, g);
  }
};

GroundSlsqp::GroundSlsqp(int n, GroundFormulation f) : impl_(std::make_unique<Impl>(n, f)) {
  impl_->f.resize(static_cast<size_t>(n));
  impl_->df_dl.resize(static_cast<size_t>(n));
  impl_->df_dp.resize(static_cast<size_t>(n));
}

GroundSlsqp::~GroundSlsqp() = default;

GroundFormulation GroundSlsqp::formulation() const { return impl_->form; }

AllocationResult GroundSlsqp::Solve(const GroundProblem& p, const Eigen::VectorXd& lambda0, const Eigen::VectorXd& phi0,
                                    const SlsqpOptions& o) {
  Impl& s = *impl_;
  s.p = &p;
  s.nj = p.n_joints;
  s.nv = 2 * s.n + s.nj + (s.full() ? 3 : 0);
  s.evaluations = 0;
  // The problem's dimensions change with the formulation only, so the optimizer is rebuilt per
  // call (cheap compared with the solve); constraints point at this call's blocks.
  nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(s.nv));
  opt.set_min_objective(&Impl::Cost, &s);
  opt.add_equality_mconstraint(&Impl::EqCb, &s,
                               std::vector<double>(static_cast<size_t>(s.Eq().rows()), o.constraint_tol));
  opt.add_inequality_mconstraint(&Impl::IneqCb, &s,
                                 std::vector<double>(static_cast<size_t>(s.Ineq().rows()), o.constraint_tol));
  std::vector<double> lo(static_cast<size_t>(s.nv)), hi(static_cast<size_t>(s.nv)), x(static_cast<size_t>(s.nv), 0.0);
  Eigen::VectorXd phi_lo, phi_hi;
  VectoringRange(p, phi_lo, phi_hi, p.vertical_margin_rad);
  for (int i = 0; i < s.n; ++i) {
    lo[static_cast<size_t>(i)] = 0.0;
    hi[static_cast<size_t>(i)] = p.g.max_thrust_N[i];
    lo[static_cast<size_t>(s.n + i)] = phi_lo[i];
    hi[static_cast<size_t>(s.n + i)] = phi_hi[i];
    x[static_cast<size_t>(i)] = std::clamp(lambda0[i], 0.0, p.g.max_thrust_N[i]);
    x[static_cast<size_t>(s.n + i)] = std::clamp(phi0[i], phi_lo[i], phi_hi[i]);
  }
  Eigen::VectorXd l0 = Eigen::Map<Eigen::VectorXd>(x.data(), s.n),
                  f0 = Eigen::Map<Eigen::VectorXd>(x.data() + s.n, s.n);
  const Eigen::Vector3d fc0 = SubstitutedContactForce(p, l0, f0);
  const Eigen::VectorXd tau0 = JointTorques(p, l0, f0, fc0);
  for (int j = 0; j < s.nj; ++j) {
    lo[static_cast<size_t>(2 * s.n + j)] = -p.tau_max;
    hi[static_cast<size_t>(2 * s.n + j)] = p.tau_max;
    x[static_cast<size_t>(2 * s.n + j)] = std::clamp(tau0[j], -p.tau_max, p.tau_max);
  }
  if (s.full()) {
    for (int k = 0; k < 3; ++k) {
      lo[static_cast<size_t>(2 * s.n + s.nj + k)] = -HUGE_VAL;
      hi[static_cast<size_t>(2 * s.n + s.nj + k)] = HUGE_VAL;
      x[static_cast<size_t>(2 * s.n + s.nj + k)] = fc0[k];
    }
  }
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_xtol_rel(o.xtol_rel);
  opt.set_maxeval(o.max_evaluations);
  opt.set_maxtime(o.max_time_s);
  AllocationResult r;
  r.stage = Stage::kSlsqp;
  nlopt::result code = nlopt::FAILURE;
  std::string error;
  double fval = 0.0;
  try {
    code = opt.optimize(x, fval);
  } catch (const std::exception& e) {
    error = e.what();
  }
  r.lambda = Eigen::Map<Eigen::VectorXd>(x.data(), s.n);
  r.phi = Eigen::Map<Eigen::VectorXd>(x.data() + s.n, s.n);
  r.tau_joint = Eigen::Map<Eigen::VectorXd>(x.data() + 2 * s.n, s.nj);
  r.contact_force = s.full() ? Eigen::Vector3d(Eigen::Map<Eigen::Vector3d>(x.data() + 2 * s.n + s.nj))
                             : SubstitutedContactForce(p, r.lambda, r.phi);
  r.iterations = s.evaluations;
  const GroundCheck c = CheckGroundSolution(p, r.lambda, r.phi);
  r.residual = c.moment_residual;
  r.max_violation = c.max_violation;
  for (int i = 0; i < s.n; ++i) {
    if (r.lambda[i] >= p.g.max_thrust_N[i] - 1e-9) r.saturated_mask |= 1u << i;
  }
  if (!r.lambda.allFinite() || !r.phi.allFinite()) {
    r.reason = "slsqp produced a non-finite iterate";
  } else if (c.moment_residual > 1e-6 || c.max_violation > 1e-6) {
    r.infeasible = true;
    r.reason = "slsqp " + (error.empty() ? "code " + std::to_string(static_cast<int>(code)) : error) +
               ": moment residual " + std::to_string(c.moment_residual) + " Nm, constraint violation " +
               std::to_string(c.max_violation);
  } else {
    r.ok = true;
  }
  return r;
}

}  // namespace delta::allocation
