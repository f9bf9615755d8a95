#include "delta/allocation/small_qp.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>

namespace delta::alloc {

namespace {
// Fixed-capacity storage: allocation problems stay below these sizes (7 links in elastic mode:
// 37 variables, 71 constraints), so the solver works without heap allocation in its loop.
constexpr int kMaxVars = 48, kMaxCons = 96;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVars, kMaxVars>;
using ConsMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVars, kMaxCons>;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxVars, 1>;
using ConsVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxCons, 1>;
}  // namespace

// Goldfarb-Idnani dual active-set method (Math. Programming 27, 1983), dense form: constraints
// are written n_j'x >= b_j (inequalities) or = b_j (equalities, added first and never dropped).
// Starting from the unconstrained minimiser, the most violated constraint is added; partial
// steps drop constraints whose multipliers would turn negative. Finite for strictly convex QPs.
QpResult SolveSmallQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& Aeq, const Eigen::VectorXd& beq,
                      const Eigen::MatrixXd& Ain, const Eigen::VectorXd& bin, int max_iterations) {
  const Eigen::LLT<Eigen::MatrixXd> llt(H);
  if (llt.info() != Eigen::Success) {
    QpResult r;
    r.reason = "Hessian is not positive definite";
    return r;
  }
  return SolveSmallQp(llt, g, Aeq, beq, Ain, bin, max_iterations);
}

QpResult SolveSmallQp(const Eigen::LLT<Eigen::MatrixXd>& H_factor, const Eigen::VectorXd& g, const Eigen::MatrixXd& Aeq, const Eigen::VectorXd& beq,
                      const Eigen::MatrixXd& Ain, const Eigen::VectorXd& bin, int max_iterations) {
  const int n = static_cast<int>(H_factor.rows()), me = static_cast<int>(Aeq.rows()), mi = static_cast<int>(Ain.rows());
  QpResult r;
  if (n > kMaxVars || me + mi > kMaxCons) {
    r.reason = "problem larger than the solver's capacity";
    return r;
  }
  if (H_factor.info() != Eigen::Success) {
    r.reason = "Hessian is not positive definite";
    return r;
  }
  const Mat Hinv = H_factor.solve(Mat::Identity(n, n));
  const double hscale = Hinv.norm();
  // All constraint normals in >= form, equalities first: column c, right-hand side b[c].
  ConsMat Nall(n, me + mi);
  ConsVec ball(me + mi);
  Nall.leftCols(me) = Aeq.transpose();
  ball.head(me) = beq;
  Nall.rightCols(mi) = -Ain.transpose();
  ball.tail(mi) = -bin;
  Vec x = -Hinv * g;
  std::vector<int> active;  // columns of Nall
  std::vector<char> is_active(static_cast<size_t>(me + mi), 0);
  std::vector<double> u;
  active.reserve(static_cast<size_t>(n));
  u.reserve(static_cast<size_t>(n));
  Mat N(n, n), HN(n, n), M;
  Vec z(n), rr(n), np(n);
  ConsVec slack(mi);
  Eigen::LLT<Mat> mllt(n);
  auto directions = [&](const Vec& np) -> bool {
    const int q = static_cast<int>(active.size());
    if (q == 0) {
      z.noalias() = Hinv * np;
      rr.resize(0);
      return true;
    }
    if (q > n) return false;
    for (int k = 0; k < q; ++k) N.col(k) = Nall.col(active[static_cast<size_t>(k)]);
    // Coefficient-based products: at these sizes Eigen's blocked GEMM spends its time packing.
    HN.leftCols(q).noalias() = Hinv.lazyProduct(N.leftCols(q));
    M.noalias() = N.leftCols(q).transpose().lazyProduct(HN.leftCols(q));
    mllt.compute(M);
    if (mllt.info() != Eigen::Success) return false;
    rr = mllt.solve(HN.leftCols(q).transpose() * np);
    z.noalias() = Hinv * (np - N.leftCols(q) * rr);
    return true;
  };
  auto add = [&](int c, double multiplier) {
    active.push_back(c);
    is_active[static_cast<size_t>(c)] = 1;
    u.push_back(multiplier);
  };
  for (int k = 0; k < me; ++k) {
    np = Nall.col(k);
    if (!directions(np) || std::abs(z.dot(np)) < 1e-12 * (1.0 + np.squaredNorm() * hscale)) {
      r.reason = "equality constraints are linearly dependent";
      return r;
    }
    const double t = -(np.dot(x) - ball[k]) / z.dot(np);
    x += t * z;
    for (size_t a = 0; a < u.size(); ++a) u[a] -= t * rr[static_cast<Eigen::Index>(a)];
    add(k, t);
  }
  for (int it = 1; it <= max_iterations; ++it) {
    r.iterations = it;
    slack.noalias() = Nall.rightCols(mi).transpose() * x;
    slack -= ball.tail(mi);
    int p = -1;
    double worst = -1e-10;
    for (int j = 0; j < mi; ++j) {
      if (!is_active[static_cast<size_t>(me + j)] && slack[j] < worst) {
        worst = slack[j];
        p = me + j;
      }
    }
    if (p < 0) {
      r.ok = true;
      r.x = x;
      r.y_eq = Eigen::VectorXd::Zero(me);
      r.y_in = Eigen::VectorXd::Zero(mi);
      for (size_t a = 0; a < active.size(); ++a) {
        if (active[a] < me) r.y_eq[active[a]] = u[a];
        else r.y_in[active[a] - me] = u[a];
      }
      return r;
    }
    np = Nall.col(p);
    double up = 0.0;
    for (int inner = 0; inner <= n + mi + me; ++inner) {
      if (!directions(np)) {
        r.reason = "active set became degenerate";
        return r;
      }
      double t1 = std::numeric_limits<double>::infinity();
      int drop = -1;
      for (size_t a = 0; a < active.size(); ++a) {
        if (active[a] < me) continue;  // equalities stay
        const double ra = rr[static_cast<Eigen::Index>(a)];
        if (ra > 1e-14 && u[a] / ra < t1) {
          t1 = u[a] / ra;
          drop = static_cast<int>(a);
        }
      }
      const double zn = z.dot(np);
      // Relative test: a constraint (nearly) dependent on the active set gives no primal step.
      const bool no_primal_step = std::abs(zn) < 1e-11 * (1.0 + np.squaredNorm() * hscale);
      if (no_primal_step && drop < 0) {
        r.reason = "constraints are infeasible";
        r.x = x;
        return r;
      }
      const double t2 = no_primal_step ? std::numeric_limits<double>::infinity() : -(np.dot(x) - ball[p]) / zn;
      const double t = std::min(t1, t2);
      if (!no_primal_step) x += t * z;
      for (size_t a = 0; a < u.size(); ++a) u[a] -= t * rr[static_cast<Eigen::Index>(a)];
      up += t;
      if (t2 <= t1) {
        add(p, up);
        break;
      }
      is_active[static_cast<size_t>(active[static_cast<size_t>(drop)])] = 0;
      active.erase(active.begin() + drop);
      u.erase(u.begin() + drop);
    }
  }
  r.reason = "active set did not settle in " + std::to_string(max_iterations) + " iterations";
  r.x = x;
  return r;
}

}  // namespace delta::alloc
