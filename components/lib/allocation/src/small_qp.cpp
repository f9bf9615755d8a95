#include "delta/allocation/small_qp.hpp"

#include <cmath>
#include <limits>

namespace delta::allocation {

namespace {
// Fixed-capacity storage: allocation problems stay below these sizes (7 links in elastic mode:
// 37 variables, 71 constraints), so the solver works without heap allocation in its loop.
constexpr int kMaxVars = 48, kMaxCons = 96;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVars, kMaxVars>;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxVars, 1>;
using ConsVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxCons, 1>;
using IndexVec = Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxVars, 1>;

// The factorisation Goldfarb and Idnani carry through the active-set changes: with H = L L' and
// the active normals N (q columns), J = L^-T Q and R upper triangular such that J' N = [R; 0].
// The first q columns of J span the active normals (in the metric of H), the others their null
// space, so each step costs O(n^2) plane rotations instead of refactorising N' H^-1 N.
class ActiveSetFactor {
 public:
  // J = L^-T by back substitution, column by column (upper triangular; row i of L' is column i
  // of L, contiguous): a third of the time Eigen's blocked triangular solve took at these sizes.
  explicit ActiveSetFactor(ConstMatRef L) : n_(static_cast<int>(L.rows())), J_(Mat::Zero(n_, n_)), R_(n_, n_), d_(n_) {
    for (int k = 0; k < n_; ++k) {
      J_(k, k) = 1.0 / L(k, k);
      for (int i = k - 1; i >= 0; --i)
        J_(i, k) = -L.col(i).segment(i + 1, k - i).dot(J_.col(k).segment(i + 1, k - i)) / L(i, i);
    }
  }
  int size() const { return q_; }
  const Mat& J() const { return J_; }
  // For the normal np of a candidate constraint: d = J' np, the primal direction z (np's
  // component in the null space of the active normals) and the change r of the active
  // multipliers per unit of the candidate's multiplier.
  // `unit` >= 0: np is sign * e_unit (a bound), and d is a row of J.
  void Directions(const Vec& np, int unit, double sign, Vec& z, Vec& r) {
    if (unit >= 0)
      d_ = sign * J_.row(unit).transpose();
    else
      d_.noalias() = J_.transpose() * np;
    z.noalias() = J_.rightCols(n_ - q_) * d_.tail(n_ - q_);
    r = d_.head(q_);
    R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r);
  }
  // Appends the candidate whose d the last Directions call computed: rotations fold d's tail
  // into its element q, which becomes R's new diagonal entry.
  void Add() {
    for (int i = n_ - 1; i > q_; --i) Rotate(i - 1, i, d_[i - 1], d_[i]);
    R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
    ++q_;
  }
  // Removes active constraint k: R loses column k, and rotations restore its triangular form.
  void Drop(int k) {
    for (int c = k; c + 1 < q_; ++c) R_.col(c).head(c + 2) = R_.col(c + 1).head(c + 2);
    for (int j = k; j + 1 < q_; ++j) {
      const double a = R_(j, j), b = R_(j + 1, j);
      const double h = std::sqrt(a * a + b * b);
      if (h == 0.0) continue;
      const double c = a / h, s = b / h;
      for (int l = j; l + 1 < q_; ++l) {
        const double rj = R_(j, l), rk = R_(j + 1, l);
        R_(j, l) = c * rj + s * rk;
        R_(j + 1, l) = -s * rj + c * rk;
      }
      RotateColumns(j, j + 1, c, s);
    }
    --q_;
  }

 private:
  // Zeroes b = d_[j] against a = d_[i] by rotating columns i, j of J (d = J' np changes alike).
  void Rotate(int i, int j, double a, double b) {
    if (b == 0.0) return;
    const double h = std::sqrt(a * a + b * b), c = a / h, s = b / h;
    d_[i] = h;
    d_[j] = 0.0;
    RotateColumns(i, j, c, s);
  }
  void RotateColumns(int i, int j, double c, double s) {
    for (int r = 0; r < n_; ++r) {
      const double ji = J_(r, i), jj = J_(r, j);
      J_(r, i) = c * ji + s * jj;
      J_(r, j) = -s * ji + c * jj;
    }
  }

  int n_, q_ = 0;
  Mat J_, R_;
  Vec d_;
};

// The constraints in the form n_c'x >= b_c (or = b_c), indexed c = 0.. over the equalities, the
// general inequalities, the lower bounds and the upper bounds, read in place from the caller's
// matrices: a bound's normal is a unit vector, and its slack costs one subtraction.
class Constraints {
 public:
  Constraints(ConstMatRef Aeq, ConstVecRef beq, ConstMatRef Ain, ConstVecRef bin, ConstVecRef lower, ConstVecRef upper)
      : Aeq_(Aeq),
        Ain_(Ain),
        beq_(beq),
        bin_(bin),
        lower_(lower),
        upper_(upper),
        me_(static_cast<int>(Aeq.rows())),
        mi_(static_cast<int>(Ain.rows())),
        nb_(static_cast<int>(lower.size())) {}
  int equalities() const { return me_; }
  int count() const { return me_ + mi_ + 2 * nb_; }
  // Fills np; for a bound also its variable and sign (else unit = -1).
  void Normal(int c, Vec& np, int& unit, double& sign) const {
    unit = -1;
    sign = 1.0;
    if (c < me_) {
      np = Aeq_.row(c).transpose();
    } else if (c < me_ + mi_) {
      np = -Ain_.row(c - me_).transpose();
    } else {
      unit = Bound(c);
      sign = c < me_ + mi_ + nb_ ? 1.0 : -1.0;
      np.setZero();
      np[unit] = sign;
    }
  }
  // n_c'x - b_c
  double Residual(int c, const Vec& x) const {
    if (c < me_) return Aeq_.row(c).dot(x) - beq_[c];
    if (c < me_ + mi_) return bin_[c - me_] - Ain_.row(c - me_).dot(x);
    const int i = Bound(c);
    return c < me_ + mi_ + nb_ ? x[i] - lower_[i] : upper_[i] - x[i];
  }
  // The inactive inequality with the most negative residual below -tol, or -1.
  template <class Active>
  int MostViolated(const Vec& x, const Active& is_active, ConsVec& slack, double tol) const {
    slack.head(mi_).noalias() = -(Ain_ * x);
    slack.head(mi_) += bin_;
    slack.segment(mi_, nb_) = x.head(nb_) - lower_;
    slack.segment(mi_ + nb_, nb_) = upper_ - x.head(nb_);
    int p = -1;
    double worst = -tol;
    for (int j = 0; j < mi_ + 2 * nb_; ++j) {
      if (!is_active[me_ + j] && slack[j] < worst) {
        worst = slack[j];
        p = me_ + j;
      }
    }
    return p;
  }
  // Scatters the active multipliers into the result's vectors.
  template <class Index>
  void Multipliers(const Index& active, const Vec& u, int q, QpResult& r) const {
    r.y_eq.setZero(me_);
    r.y_in.setZero(mi_);
    r.y_lower.setZero(nb_);
    r.y_upper.setZero(nb_);
    for (int a = 0; a < q; ++a) {
      const int c = active[a];
      if (c < me_)
        r.y_eq[c] = u[a];
      else if (c < me_ + mi_)
        r.y_in[c - me_] = u[a];
      else if (c < me_ + mi_ + nb_)
        r.y_lower[Bound(c)] = u[a];
      else
        r.y_upper[Bound(c)] = u[a];
    }
  }

 private:
  int Bound(int c) const { return (c - me_ - mi_) % nb_; }
  ConstMatRef Aeq_, Ain_;
  ConstVecRef beq_, bin_, lower_, upper_;
  int me_, mi_, nb_;
};

// Goldfarb-Idnani dual active-set method (Math. Programming 27, 1983). Starting from the
// unconstrained minimiser, the equalities are added (and never dropped), then the most violated
// inequality at each iteration; partial steps drop constraints whose multipliers would turn
// negative. Finite for strictly convex QPs.
void SolveWithFactor(ConstMatRef L, ConstVecRef g, const Constraints& cons, int max_iterations, QpResult& r) {
  const int n = static_cast<int>(L.rows()), me = cons.equalities();
  ActiveSetFactor f(L);
  // trace(H^-1): the scale of z'np for a unit normal, for the relative dependence tests.
  const double hscale = f.J().squaredNorm();
  Vec x = -(f.J() * (f.J().transpose() * g));
  IndexVec active(n);  // constraint indices, in the factor's order
  Vec u(n), z(n), rr(n), np(n);
  ConsVec slack(cons.count() - me);
  Eigen::Matrix<char, Eigen::Dynamic, 1, 0, kMaxCons, 1> is_active =
      Eigen::Matrix<char, Eigen::Dynamic, 1, 0, kMaxCons, 1>::Zero(cons.count());
  auto add = [&](int c, double multiplier) {
    active[f.size()] = c;
    u[f.size()] = multiplier;
    is_active[c] = 1;
    f.Add();
  };
  auto dependent = [&](double zn) { return std::abs(zn) < 1e-11 * (1.0 + np.squaredNorm() * hscale); };
  int unit = -1;
  double sign = 1.0;
  for (int k = 0; k < me; ++k) {
    cons.Normal(k, np, unit, sign);
    f.Directions(np, unit, sign, z, rr);
    const double zn = z.dot(np);
    if (dependent(zn)) {
      r.reason = "equality constraints are linearly dependent";
      return;
    }
    const double t = -cons.Residual(k, x) / zn;
    x += t * z;
    u.head(f.size()) -= t * rr;
    add(k, t);
  }
  for (int it = 1; it <= max_iterations; ++it) {
    r.iterations = it;
    const int p = cons.MostViolated(x, is_active, slack, 1e-10);
    if (p < 0) {
      r.ok = true;
      r.x = x;
      cons.Multipliers(active, u, f.size(), r);
      return;
    }
    cons.Normal(p, np, unit, sign);
    double up = 0.0;
    for (int inner = 0; inner <= n + 1; ++inner) {
      f.Directions(np, unit, sign, z, rr);
      double t1 = std::numeric_limits<double>::infinity();
      int drop = -1;
      for (int a = 0; a < f.size(); ++a) {
        if (active[a] < me) continue;  // equalities stay
        if (rr[a] > 1e-14 && u[a] / rr[a] < t1) {
          t1 = u[a] / rr[a];
          drop = a;
        }
      }
      const double zn = z.dot(np);
      // A constraint (nearly) dependent on the active set gives no primal step.
      const bool no_primal_step = dependent(zn);
      if (no_primal_step && drop < 0) {
        r.reason = "constraints are infeasible";
        r.x = x;
        return;
      }
      const double t2 = no_primal_step ? std::numeric_limits<double>::infinity() : -cons.Residual(p, x) / zn;
      const double t = std::min(t1, t2);
      if (!no_primal_step) x += t * z;
      u.head(f.size()) -= t * rr;
      up += t;
      if (t2 <= t1) {
        add(p, up);
        break;
      }
      is_active[active[drop]] = 0;
      for (int a = drop; a + 1 < f.size(); ++a) {
        active[a] = active[a + 1];
        u[a] = u[a + 1];
      }
      f.Drop(drop);
    }
  }
  r.reason = "active set did not settle in " + std::to_string(max_iterations) + " iterations";
  r.x = x;
}

bool WithinCapacity(int n, int m, QpResult& r) {
  if (n <= kMaxVars && m <= kMaxCons) return true;
  r.reason = "problem larger than the solver's capacity";
  return false;
}

}  // namespace

QpResult SolveSmallQp(ConstMatRef H, ConstVecRef g, ConstMatRef Aeq, ConstVecRef beq, ConstMatRef Ain, ConstVecRef bin,
                      int max_iterations) {
  QpResult r;
  if (!WithinCapacity(static_cast<int>(H.rows()), static_cast<int>(Aeq.rows() + Ain.rows()), r)) return r;
  const Eigen::LLT<Mat> llt(H);
  if (llt.info() != Eigen::Success) {
    r.reason = "Hessian is not positive definite";
    return r;
  }
  SolveWithFactor(llt.matrixLLT(), g, Constraints(Aeq, beq, Ain, bin, Vec(0), Vec(0)), max_iterations, r);
  return r;
}

void SolveSmallQpFactored(ConstMatRef L, ConstVecRef g, ConstMatRef Aeq, ConstVecRef beq, ConstMatRef Ain,
                          ConstVecRef bin, ConstVecRef lower, ConstVecRef upper, QpResult& out, int max_iterations) {
  out.ok = false;
  out.iterations = 0;
  out.reason.clear();
  const int n = static_cast<int>(L.rows()), nb = static_cast<int>(lower.size());
  if (upper.size() != nb || (nb != 0 && nb != n)) {
    out.reason = "bounds must be given for all " + std::to_string(n) + " variables or none";
    return;
  }
  if (!WithinCapacity(n, static_cast<int>(Aeq.rows() + Ain.rows()) + 2 * nb, out)) return;
  SolveWithFactor(L, g, Constraints(Aeq, beq, Ain, bin, lower, upper), max_iterations, out);
}

}  // namespace delta::allocation
