#pragma once
// Dense convex QP for allocation-sized problems (<= ~20 variables, <= ~40 constraints):
//   minimise 1/2 x'Hx + g'x  subject to  Aeq x = beq,  Ain x <= bin,   H positive definite.
// Primal-dual active set: solve the KKT system of the equalities plus the working set; drop
// the working constraint with the most negative multiplier, else add the most violated one.
// Cross-checked against NLopt SLSQP through the ground allocation tests.
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace delta::alloc {

struct QpResult {
  bool ok = false;
  Eigen::VectorXd x;
  // Multipliers with L = 1/2 x'Hx + g'x - y_eq'(Aeq x - beq) + y_in'(Ain x - bin), y_in >= 0.
  Eigen::VectorXd y_eq, y_in;
  int iterations = 0;
  std::string reason;
};

QpResult SolveSmallQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& Aeq, const Eigen::VectorXd& beq,
                      const Eigen::MatrixXd& Ain, const Eigen::VectorXd& bin, int max_iterations = 60);
// The same with H given by its Cholesky factor (a caller that has just checked H for positive
// definiteness need not factorise it twice).
QpResult SolveSmallQp(const Eigen::LLT<Eigen::MatrixXd>& H_factor, const Eigen::VectorXd& g, const Eigen::MatrixXd& Aeq, const Eigen::VectorXd& beq,
                      const Eigen::MatrixXd& Ain, const Eigen::VectorXd& bin, int max_iterations = 60);

}  // namespace delta::alloc
