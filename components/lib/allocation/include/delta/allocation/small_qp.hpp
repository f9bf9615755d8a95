#pragma once
// Dense strictly convex QP for allocation-sized problems (up to 48 variables, 96 constraints):
//   minimise 1/2 x'Hx + g'x  subject to  Aeq x = beq,  Ain x <= bin,  [lower <= x <= upper],
//   H positive definite.
// Goldfarb-Idnani dual active set: from the unconstrained minimiser, add the most violated
// constraint, dropping those whose multipliers would turn negative, with the factorisation of
// the active set updated by plane rotations. Tested on the KKT conditions of random QPs, and
// cross-checked against NLopt SLSQP through the ground allocation tests.
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace delta::allocation {

struct QpResult {
  bool ok = false;
  Eigen::VectorXd x;
  // Multipliers with L = 1/2 x'Hx + g'x - y_eq'(Aeq x - beq) + y_in'(Ain x - bin)
  //                     - y_lower'(x - lower) + y_upper'(x - upper),   y_in, y_lower, y_upper >= 0.
  Eigen::VectorXd y_eq, y_in, y_lower, y_upper;
  int iterations = 0;
  std::string reason;
};

using ConstMatRef = Eigen::Ref<const Eigen::MatrixXd>;
using ConstVecRef = Eigen::Ref<const Eigen::VectorXd>;

QpResult SolveSmallQp(ConstMatRef H, ConstVecRef g, ConstMatRef Aeq, ConstVecRef beq, ConstMatRef Ain, ConstVecRef bin,
                      int max_iterations = 60);
// The same with bounds lower <= x <= upper (both of size n, or both empty for none) and H given
// by its Cholesky factor L (H = L L', in the lower triangle; the upper one is not read), written
// into `out`: a caller that has just factorised H to test it need not do so twice, and one that
// reuses `out` makes no heap allocation once its vectors have their sizes. Bounds cost far less
// than the same rows in Ain (no product to find their slack).
void SolveSmallQpFactored(ConstMatRef L, ConstVecRef g, ConstMatRef Aeq, ConstVecRef beq, ConstMatRef Ain,
                          ConstVecRef bin, ConstVecRef lower, ConstVecRef upper, QpResult& out,
                          int max_iterations = 60);

}  // namespace delta::allocation
