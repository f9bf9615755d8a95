#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "delta/allocation/small_qp.hpp"

namespace delta::alloc {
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
    const auto r = SolveSmallQp(H, -a, Aeq, Eigen::VectorXd::Ones(1), -Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Zero(n));
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_LT((r.x - ProjectOntoSimplex(a)).norm(), 1e-10) << t;
  }
}

// Random strictly convex QPs, feasible by construction, some with repeated or opposite
// constraint rows (degenerate active sets): the result must satisfy the KKT conditions, which
// for a convex QP certify the optimum independently of how it was found.
TEST(SmallQpTest, RandomQpsSatisfyTheKktConditions) {
  std::mt19937 rng(11);
  std::normal_distribution<double> N(0, 1);
  std::uniform_int_distribution<int> coin(0, 2);
  int with_active_inequalities = 0;
  for (int t = 0; t < 500; ++t) {
    const int n = 2 + t % 13, me = std::min(t % 4, n - 1), mi = n + t % (2 * n + 1);
    Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return N(rng); });
    const Eigen::MatrixXd H = B * B.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd g = 5.0 * Eigen::VectorXd::NullaryExpr(n, [&] { return N(rng); });
    const Eigen::VectorXd x0 = Eigen::VectorXd::NullaryExpr(n, [&] { return N(rng); });
    const Eigen::MatrixXd Aeq = Eigen::MatrixXd::NullaryExpr(me, n, [&] { return N(rng); });
    Eigen::MatrixXd Ain = Eigen::MatrixXd::NullaryExpr(mi, n, [&] { return N(rng); });
    if (t % 3 == 0 && mi >= 3) {
      Ain.row(1) = Ain.row(0);            // a repeated row
      Ain.row(2) = -Ain.row(0);           // and its opposite: an equality written as two rows
    }
    Eigen::VectorXd bin = Ain * x0;
    for (int j = 0; j < mi; ++j) bin[j] += coin(rng) == 0 ? 0.0 : std::abs(N(rng));
    if (t % 3 == 0 && mi >= 3) bin[0] = bin[1] = Ain.row(0).dot(x0), bin[2] = -bin[0];
    const auto r = SolveSmallQp(H, g, Aeq, Aeq * x0, Ain, bin);
    ASSERT_TRUE(r.ok) << "trial " << t << ": " << r.reason;
    const Eigen::VectorXd s = Ain * r.x - bin;
    EXPECT_LT((Aeq * r.x - Aeq * x0).norm(), 1e-9) << t;
    EXPECT_LT(s.maxCoeff(), 1e-9) << t;
    EXPECT_GT(r.y_in.minCoeff(), -1e-12) << t;
    EXPECT_LT(r.y_in.cwiseProduct(s).cwiseAbs().maxCoeff(), 1e-8) << t;
    const Eigen::VectorXd stationarity = H * r.x + g - Aeq.transpose() * r.y_eq + Ain.transpose() * r.y_in;
    EXPECT_LT(stationarity.cwiseAbs().maxCoeff(), 1e-8 * (1.0 + g.cwiseAbs().maxCoeff())) << t;
    with_active_inequalities += r.y_in.maxCoeff() > 1e-9;
  }
  EXPECT_GT(with_active_inequalities, 400);  // the constraints shaped most optima
}

TEST(SmallQpTest, ReportsInfeasibleConstraints) {
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd Ain(2, 2);
  Ain << 1, 0, -1, 0;  // x0 <= -1 and x0 >= 1
  const auto r = SolveSmallQp(H, Eigen::VectorXd::Zero(2), Eigen::MatrixXd(0, 2), Eigen::VectorXd(0), Ain, Eigen::Vector2d(-1, -1));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "constraints are infeasible");
}

}  // namespace
}  // namespace delta::alloc
