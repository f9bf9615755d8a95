#include <cmath>
#include <utility>

#include <nlopt.hpp>

#include "delta/allocation/flight_allocation.hpp"

namespace delta::allocation {

struct FlightSlsqp::Impl {
  explicit Impl(int n) : n(n), opt(nlopt::LD_SLSQP, static_cast<unsigned>(2 * n)) {}
  int n;
  nlopt::opt opt;
  // Data of the current call; the callbacks only read it.
  const model::RotorGeometry* g = nullptr;
  Wrench w = Wrench::Zero();
  int evaluations = 0;

  static double Cost(unsigned nv, const double* x, double* grad, void* data) {
    auto* self = static_cast<Impl*>(data);
    ++self->evaluations;
    double c = 0.0;
    for (int i = 0; i < self->n; ++i) c += x[i] * x[i];
    if (grad) {
      for (unsigned j = 0; j < nv; ++j) grad[j] = j < static_cast<unsigned>(self->n) ? 2.0 * x[j] : 0.0;
    }
    return c;
  }

  static void Equality(unsigned m, double* result, unsigned nv, const double* x, double* grad, void* data) {
    auto* self = static_cast<Impl*>(data);
    const model::RotorGeometry& g = *self->g;
    Wrench sum = -self->w;
    for (int i = 0; i < self->n; ++i) {
      const size_t s = static_cast<size_t>(i);
      const Eigen::Vector3d u = g.R[s] * model::RotorGeometry::Dir(g.tilt_rad[i], x[self->n + i]);
      const Eigen::Vector3d du = g.R[s] * model::RotorGeometry::DirDerivative(g.tilt_rad[i], x[self->n + i]);
      Wrench col, dcol;
      col << u, g.M_cog[s] * u;
      dcol << du, g.M_cog[s] * du;
      sum += x[i] * col;
      if (grad) {
        for (unsigned k = 0; k < m; ++k) {
          grad[k * nv + static_cast<unsigned>(i)] = col[k];
          grad[k * nv + static_cast<unsigned>(self->n + i)] = x[i] * dcol[k];
        }
      }
    }
    for (unsigned k = 0; k < m; ++k) result[k] = sum[k];
  }
};

FlightSlsqp::FlightSlsqp(int n) : impl_(std::make_unique<Impl>(n)) {
  impl_->opt.set_min_objective(&Impl::Cost, impl_.get());
  impl_->opt.add_equality_mconstraint(&Impl::Equality, impl_.get(), std::vector<double>(6, 1e-9));
}

FlightSlsqp::~FlightSlsqp() = default;

AllocationResult FlightSlsqp::Solve(const model::RotorGeometry& g, const Wrench& w, const Eigen::VectorXd& lambda0,
                                    const Eigen::VectorXd& phi0, const SlsqpOptions& o) {
  Impl& s = *impl_;
  const int n = s.n;
  s.g = &g;
  s.w = w;
  s.evaluations = 0;
  std::vector<double> lo(static_cast<size_t>(2 * n)), hi(static_cast<size_t>(2 * n)), x(static_cast<size_t>(2 * n));
  for (int i = 0; i < n; ++i) {
    const size_t a = static_cast<size_t>(i), b = static_cast<size_t>(n + i);
    lo[a] = 0.0;
    hi[a] = g.max_thrust_N[i];
    lo[b] = g.phi_lower;
    hi[b] = g.phi_upper;
    x[a] = std::clamp(lambda0[i], lo[a], hi[a]);
    x[b] = std::clamp(phi0[i], lo[b], hi[b]);
  }
  s.opt.set_lower_bounds(lo);
  s.opt.set_upper_bounds(hi);
  s.opt.set_xtol_rel(o.xtol_rel);
  s.opt.set_maxeval(o.max_evaluations);
  s.opt.set_maxtime(o.max_time_s);
  AllocationResult r;
  r.stage = Stage::kSlsqp;
  nlopt::result code = nlopt::FAILURE;
  double f = 0.0;
  std::string error;
  try {
    code = s.opt.optimize(x, f);
  } catch (const std::exception& e) {
    // NLopt's C++ API throws on roundoff-limited and forced stops; x still holds its last iterate.
    error = e.what();
  }
  r.lambda.resize(n);
  r.phi.resize(n);
  for (int i = 0; i < n; ++i) {
    r.lambda[i] = x[static_cast<size_t>(i)];
    r.phi[i] = x[static_cast<size_t>(n + i)];
  }
  r.iterations = s.evaluations;
  r.residual = (model::WrenchAtCog(g, r.lambda, r.phi) - w).norm();
  for (int i = 0; i < n; ++i) {
    if (r.lambda[i] >= g.max_thrust_N[i] - 1e-9) r.saturated_mask |= 1u << i;
  }
  const bool finite = r.lambda.allFinite() && r.phi.allFinite();
  if (!finite) {
    r.reason = "slsqp produced a non-finite iterate";
  } else if (r.residual > o.constraint_tol * 10.0 * (1.0 + w.norm())) {
    r.infeasible = r.saturated_mask != 0;
    r.reason = "slsqp " + (error.empty() ? "code " + std::to_string(static_cast<int>(code)) : error) +
               ": wrench residual " + std::to_string(r.residual) + (r.infeasible ? " with thrust at its bound" : "");
  } else if (code == nlopt::MAXTIME_REACHED) {
    r.reason = "slsqp hit its time cap";
  } else {
    r.ok = true;
  }
  return r;
}

}  // namespace delta::allocation
