#include "delta/allocation/small_qp.hpp"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

namespace delta::allocation {
namespace {

// Euclidean projection onto the probability simplex, by the sort-based closed form
// (Held, Wolfe & Crowder 1974): an independent reference for the active-set QP.
Eigen::VectorXd ProjectOntoSimplex(const Eigen::VectorXd& a) {
  std::vector<double> s(a.data(), a.data() + a.size());
  std::sort(s.rbegin(), s.rend());
  double cum = 0, theta = 0;
  for (size_t k = 0; k < s.size(); ++k) {
    cum += s[k];
    const double t = (cum - 1.0) / static_cast<double>(k + 1);
    if (s[k] - t > 0) theta = t;
  }
  return (a.array() - theta).max(0.0).matrix();
}

TEST(SmallQpTest, MatchesClosedFormSimplexProjection) {
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0, 1);
  for (int t = 0; t < 200; ++t) {
    const int n = 2 + t % 12;
    Eigen::VectorXd a(n);
    for (int i = 0; i < n; ++i) a[i] = N(rng);
    // min 1/2 |x - a|^2  s.t.  sum x = 1, x >= 0
    const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd Aeq = Eigen::MatrixXd::Ones(1, n);
    const auto r =
        SolveSmallQp(H, -a, Aeq, Eigen::VectorXd::Ones(1), -Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Zero(n));
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_LT((r.x - ProjectOntoSimplex(a)).norm(), 1e-10) << t;
  }
}

// A random strictly convex QP, feasible by construction (x0 satisfies every constraint), some
// with repeated or opposite inequality rows (degenerate active sets).
struct RandomQp {
  Eigen::MatrixXd H, Aeq, Ain;
  Eigen::VectorXd g, x0, beq, bin, lower, upper;

  RandomQp(int t, std::mt19937& rng) {
    std::normal_distribution<double> N(0, 1);
    std::uniform_int_distribution<int> coin(0, 2);
    auto random = [&] { return N(rng); };
    const int n = 2 + t % 13, me = std::min(t % 4, n - 1), mi = n + t % (2 * n + 1);
    const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(n, n, random);
    H = B * B.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    g = 5.0 * Eigen::VectorXd::NullaryExpr(n, random);
    x0 = Eigen::VectorXd::NullaryExpr(n, random);
    Aeq = Eigen::MatrixXd::NullaryExpr(me, n, random);
    beq = Aeq * x0;
    Ain = Eigen::MatrixXd::NullaryExpr(mi, n, random);
    if (t % 3 == 0 && mi >= 3) {
      Ain.row(1) = Ain.row(0);   // a repeated row
      Ain.row(2) = -Ain.row(0);  // and its opposite: an equality written as two rows
    }
    bin = Ain * x0;
    for (int j = 0; j < mi; ++j) bin[j] += coin(rng) == 0 ? 0.0 : std::abs(N(rng));
    if (t % 3 == 0 && mi >= 3) bin[0] = bin[1] = Ain.row(0).dot(x0), bin[2] = -bin[0];
    lower = x0 - Eigen::VectorXd::NullaryExpr(n, [&] { return coin(rng) == 0 ? 0.0 : 0.5 * std::abs(N(rng)); });
    upper = x0 + Eigen::VectorXd::NullaryExpr(n, [&] { return coin(rng) == 0 ? 0.0 : 0.5 * std::abs(N(rng)); });
  }
};

// The KKT conditions, which for a convex QP certify the optimum independently of how it was
// found; `bounded`: with lower <= x <= upper. Returns whether an inequality or bound is active.
bool ExpectKkt(const RandomQp& q, const QpResult& r, bool bounded, int t) {
  EXPECT_TRUE(r.ok) << "trial " << t << ": " << r.reason;
  if (!r.ok) return false;
  const Eigen::VectorXd s = q.Ain * r.x - q.bin;
  EXPECT_LT((q.Aeq * r.x - q.beq).norm(), 1e-9) << t;
  EXPECT_LT(s.maxCoeff(), 1e-9) << t;
  EXPECT_GT(r.y_in.minCoeff(), -1e-12) << t;
  EXPECT_LT(r.y_in.cwiseProduct(s).cwiseAbs().maxCoeff(), 1e-8) << t;
  Eigen::VectorXd stationarity = q.H * r.x + q.g - q.Aeq.transpose() * r.y_eq + q.Ain.transpose() * r.y_in;
  bool active = r.y_in.maxCoeff() > 1e-9;
  if (bounded) {
    EXPECT_GT((r.x - q.lower).minCoeff(), -1e-9) << t;
    EXPECT_GT((q.upper - r.x).minCoeff(), -1e-9) << t;
    EXPECT_GT(std::min(r.y_lower.minCoeff(), r.y_upper.minCoeff()), -1e-12) << t;
    EXPECT_LT(r.y_lower.cwiseProduct(r.x - q.lower).cwiseAbs().maxCoeff(), 1e-8) << t;
    EXPECT_LT(r.y_upper.cwiseProduct(q.upper - r.x).cwiseAbs().maxCoeff(), 1e-8) << t;
    stationarity += -r.y_lower + r.y_upper;
    active = active || std::max(r.y_lower.maxCoeff(), r.y_upper.maxCoeff()) > 1e-9;
  }
  EXPECT_LT(stationarity.cwiseAbs().maxCoeff(), 1e-8 * (1.0 + q.g.cwiseAbs().maxCoeff())) << t;
  return active;
}

TEST(SmallQpTest, RandomQpsSatisfyTheKktConditions) {
  std::mt19937 rng(11);
  int with_active_inequalities = 0;
  for (int t = 0; t < 500; ++t) {
    const RandomQp q(t, rng);
    with_active_inequalities += ExpectKkt(q, SolveSmallQp(q.H, q.g, q.Aeq, q.beq, q.Ain, q.bin), false, t);
  }
  EXPECT_GT(with_active_inequalities, 400);  // the constraints shaped most optima
}

// Bounds given apart from Ain, and H by its Cholesky factor, into one reused result.
TEST(SmallQpTest, RandomBoundedQpsFromTheFactorSatisfyTheKktConditions) {
  std::mt19937 rng(12);
  QpResult r;
  int with_active_constraints = 0;
  for (int t = 0; t < 500; ++t) {
    const RandomQp q(t, rng);
    const Eigen::LLT<Eigen::MatrixXd> llt(q.H);
    SolveSmallQpFactored(llt.matrixLLT(), q.g, q.Aeq, q.beq, q.Ain, q.bin, q.lower, q.upper, r);
    with_active_constraints += ExpectKkt(q, r, true, t);
  }
  EXPECT_GT(with_active_constraints, 450);
}

TEST(SmallQpTest, BoundsOfTheWrongSizeAreRefused) {
  const Eigen::MatrixXd L = Eigen::MatrixXd::Identity(3, 3);
  QpResult r;
  SolveSmallQpFactored(L, Eigen::VectorXd::Zero(3), Eigen::MatrixXd(0, 3), Eigen::VectorXd(0), Eigen::MatrixXd(0, 3),
                       Eigen::VectorXd(0), Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2), r);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "bounds must be given for all 3 variables or none");
}

TEST(SmallQpTest, ReportsInfeasibleConstraints) {
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd Ain(2, 2);
  Ain << 1, 0, -1, 0;  // x0 <= -1 and x0 >= 1
  const auto r = SolveSmallQp(H, Eigen::VectorXd::Zero(2), Eigen::MatrixXd(0, 2), Eigen::VectorXd(0), Ain,
                              Eigen::Vector2d(-1, -1));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "constraints are infeasible");
}

}  // namespace
}  // namespace delta::allocation
