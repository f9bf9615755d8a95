#include "delta/ik/ground_ik_slsqp.hpp"

#include <cmath>
#include <vector>

#include <nlopt.hpp>

namespace delta::ik {

namespace {

struct Problem {
  const GroundIk* ik;
  Eigen::Vector2d target;
  static GroundIkState StateOf(unsigned n, const double* x) {
    return {x[0], Eigen::Map<const Eigen::VectorXd>(x + 1, static_cast<Eigen::Index>(n - 1))};
  }
  static double Cost(unsigned n, const double* x, double* grad, void* data) {
    const auto* p = static_cast<const Problem*>(data);
    const GroundIkState s = StateOf(n, x);
    const Eigen::Vector2d e = p->ik->EndEffector(s) - p->target;
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = 2.0 * p->ik->Jacobian(s).transpose() * e;
    return e.squaredNorm();
  }
  // NLopt wants c(x) <= 0: the negated clearances, gradients by forward differences.
  static void Clearance(unsigned m, double* out, unsigned n, const double* x, double* grad, void* data) {
    const auto* p = static_cast<const Problem*>(data);
    const Eigen::VectorXd c = p->ik->Clearances(StateOf(n, x));
    for (unsigned i = 0; i < m; ++i) out[i] = -c[i];
    if (!grad) return;
    std::vector<double> xh(x, x + n);
    for (unsigned v = 0; v < n; ++v) {
      xh[v] += 1e-7;
      const Eigen::VectorXd ch = p->ik->Clearances(StateOf(n, xh.data()));
      xh[v] = x[v];
      for (unsigned i = 0; i < m; ++i) grad[i * n + v] = -(ch[i] - c[i]) / 1e-7;
    }
  }
};

}  // namespace

GroundIkResult SolveGroundIkSlsqp(const GroundIk& ik, const GroundIkState& start, const Eigen::Vector2d& target) {
  Eigen::VectorXd lower, upper;
  ik.Bounds(lower, upper);
  const unsigned n = static_cast<unsigned>(lower.size());
  Problem p{&ik, target};
  nlopt::opt opt(nlopt::LD_SLSQP, n);
  opt.set_min_objective(&Problem::Cost, &p);
  const unsigned m = static_cast<unsigned>(ik.Clearances(start).size());
  opt.add_inequality_mconstraint(&Problem::Clearance, &p, std::vector<double>(m, 1e-9));
  opt.set_lower_bounds(std::vector<double>(lower.data(), lower.data() + n));
  opt.set_upper_bounds(std::vector<double>(upper.data(), upper.data() + n));
  opt.set_ftol_abs(1e-14);
  opt.set_maxeval(500);
  std::vector<double> x(n);
  x[0] = start.psi_rad;
  for (unsigned j = 1; j < n; ++j) x[j] = start.q[j - 1];
  for (unsigned j = 0; j < n; ++j) x[j] = std::clamp(x[j], lower[j], upper[j]);
  double cost = 0.0;
  GroundIkResult r;
  try {
    opt.optimize(x, cost);
  } catch (const std::exception&) {
    // Roundoff-limited and forced stops throw; x holds the last iterate, judged below.
  }
  r.iterations = opt.get_numevals();
  r.state = Problem::StateOf(n, x.data());
  r.residual_m = (ik.EndEffector(r.state) - target).norm();
  r.reason = r.residual_m > ik.config().tolerance_m ? "SLSQP stopped away from the target" : ik.CheckState(r.state);
  r.ok = r.reason.empty();
  return r;
}

}  // namespace delta::ik
