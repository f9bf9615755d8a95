// The ground fallback chain behind GroundAllocator: the fast SQP -> SLSQP (formulation (ii)) ->
// the last good command, never NaN, each result saying which stage produced it and why.
#include <cmath>

#include "delta/allocation/ground_allocation.hpp"

namespace delta::allocation {

GroundAllocator::GroundAllocator(int n) : slsqp_(n, GroundFormulation::kSubstitutedContactForce) {}

AllocationResult GroundAllocator::Solve(const GroundProblem& p, const Eigen::VectorXd& lambda0,
                                        const Eigen::VectorXd& phi0) {
  AllocationResult fast = fast_.Solve(p, lambda0, phi0);
  if (fast.ok) {
    last_good_ = fast;
    return fast;
  }
  AllocationResult sq = slsqp_.Solve(p, lambda0, phi0);
  if (sq.ok) {
    sq.reason = "fast stage failed: " + fast.reason;
    last_good_ = sq;
    return sq;
  }
  AllocationResult r = last_good_ ? *last_good_ : (sq.lambda.allFinite() && sq.phi.allFinite() ? sq : fast);
  for (int i = 0; i < p.n; ++i) {
    if (!std::isfinite(r.lambda[i])) r.lambda[i] = 0.0;
    if (!std::isfinite(r.phi[i])) r.phi[i] = phi0[i];
  }
  r.stage = Stage::kLastGood;
  r.ok = false;
  r.infeasible = sq.infeasible;
  r.reason = "fast: " + fast.reason + "; " + sq.reason +
             (last_good_ ? "; holding the last good command" : "; no good command yet");
  return r;
}

}  // namespace delta::allocation
