#include "delta/allocation/small_qp.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace delta::alloc {

// Goldfarb-Idnani dual active-set method (Math. Programming 27, 1983), dense form: constraints
// are written n_j'x >= b_j (inequalities) or = b_j (equalities, added first and never dropped).
// Starting from the unconstrained minimiser, the most violated constraint is added; partial
// steps drop constraints whose multipliers would turn negative. Finite for strictly convex QPs.
QpResult SolveSmallQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& Aeq, const Eigen::VectorXd& beq,
                      const Eigen::MatrixXd& Ain, const Eigen::VectorXd& bin, int max_iterations) {
  const int n = static_cast<int>(H.rows()), me = static_cast<int>(Aeq.rows()), mi = static_cast<int>(Ain.rows());
  QpResult r;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
    r.reason = "Hessian is not positive definite";
    return r;
  }
  const Eigen::MatrixXd Hinv = ldlt.solve(Eigen::MatrixXd::Identity(n, n));
  Eigen::VectorXd x = -Hinv * g;
  // Active constraints: id >= 0 inequality j, id < 0 equality -id-1.
  std::vector<int> active;
  std::vector<double> u;
  auto normal = [&](int id) -> Eigen::VectorXd {
    return id >= 0 ? Eigen::VectorXd(-Ain.row(id).transpose()) : Eigen::VectorXd(Aeq.row(-id - 1).transpose());
  };
  auto rhs = [&](int id) { return id >= 0 ? -bin[id] : beq[-id - 1]; };
  Eigen::MatrixXd N;
  auto directions = [&](const Eigen::VectorXd& np, Eigen::VectorXd& z, Eigen::VectorXd& rr) -> bool {
    const int q = static_cast<int>(active.size());
    if (q == 0) {
      z = Hinv * np;
      rr.resize(0);
      return true;
    }
    N.resize(n, q);
    for (int k = 0; k < q; ++k) N.col(k) = normal(active[static_cast<size_t>(k)]);
    const Eigen::MatrixXd HN = Hinv * N;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(N.transpose() * HN);
    if (!lu.isInvertible()) return false;
    rr = lu.solve(HN.transpose() * np);
    z = Hinv * (np - N * rr);
    return true;
  };
  Eigen::VectorXd z, rr;
  for (int k = 0; k < me; ++k) {
    const int id = -k - 1;
    const Eigen::VectorXd np = normal(id);
    if (!directions(np, z, rr) || std::abs(z.dot(np)) < 1e-14) {
      r.reason = "equality constraints are linearly dependent";
      return r;
    }
    const double t = -(np.dot(x) - rhs(id)) / z.dot(np);
    x += t * z;
    for (size_t a = 0; a < u.size(); ++a) u[a] -= t * rr[static_cast<Eigen::Index>(a)];
    active.push_back(id);
    u.push_back(t);
  }
  for (int it = 1; it <= max_iterations; ++it) {
    r.iterations = it;
    int p = -1;
    double worst = -1e-10;
    for (int j = 0; j < mi; ++j) {
      bool is_active = false;
      for (int a : active) is_active = is_active || a == j;
      if (is_active) continue;
      const double s = normal(j).dot(x) - rhs(j);
      if (s < worst) {
        worst = s;
        p = j;
      }
    }
    if (p < 0) {
      r.ok = true;
      r.x = x;
      r.y_eq = Eigen::VectorXd::Zero(me);
      r.y_in = Eigen::VectorXd::Zero(mi);
      for (size_t a = 0; a < active.size(); ++a) {
        if (active[a] < 0) r.y_eq[-active[a] - 1] = u[a];
        else r.y_in[active[a]] = u[a];
      }
      return r;
    }
    const Eigen::VectorXd np = normal(p);
    double up = 0.0;
    for (int inner = 0; inner <= n + mi + me; ++inner) {
      if (!directions(np, z, rr)) {
        r.reason = "active set became degenerate";
        return r;
      }
      double t1 = std::numeric_limits<double>::infinity();
      int drop = -1;
      for (size_t a = 0; a < active.size(); ++a) {
        if (active[a] < 0) continue;  // equalities stay
        const double ra = rr[static_cast<Eigen::Index>(a)];
        if (ra > 1e-14 && u[a] / ra < t1) {
          t1 = u[a] / ra;
          drop = static_cast<int>(a);
        }
      }
      const double zn = z.dot(np);
      // Relative test: a constraint (nearly) dependent on the active set gives no primal step.
      const bool no_primal_step = std::abs(zn) < 1e-11 * (1.0 + np.squaredNorm() * Hinv.norm());
      if (no_primal_step && drop < 0) {
        r.reason = "constraints are infeasible";
        r.x = x;
        return r;
      }
      const double t2 = no_primal_step ? std::numeric_limits<double>::infinity() : -(np.dot(x) - rhs(p)) / zn;
      const double t = std::min(t1, t2);
      if (!no_primal_step) x += t * z;
      for (size_t a = 0; a < u.size(); ++a) u[a] -= t * rr[static_cast<Eigen::Index>(a)];
      up += t;
      if (t2 <= t1) {
        active.push_back(p);
        u.push_back(up);
        break;
      }
      active.erase(active.begin() + drop);
      u.erase(u.begin() + drop);
    }
  }
  r.reason = "active set did not settle in " + std::to_string(max_iterations) + " iterations";
  r.x = x;
  return r;
}

}  // namespace delta::alloc
