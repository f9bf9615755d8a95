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
