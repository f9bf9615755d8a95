#pragma once
// The NLopt reference for the ground IK: minimise |p_ee - target|^2 over [psi, q] within the same
// bounds, with every link's floor clearance >= 0, by LD_SLSQP. The hand-written solver
// (GroundIk::Solve) is cross-checked against it in the tests and benchmarked against it in
// `delta analyze ik-bench`.
#include <Eigen/Core>

#include "delta/ik/ground_ik.hpp"

namespace delta::ik {

GroundIkResult SolveGroundIkSlsqp(const GroundIk& ik, const GroundIkState& start, const Eigen::Vector2d& target);

}  // namespace delta::ik
