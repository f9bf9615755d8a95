// The flight fallback chain behind FlightAllocator: fast sequential -> SLSQP -> zero-tilt linear
// (within the actuator limits) -> the last good command -> the SLSQP iterate clipped to the
// limits, each result saying which stage produced it and why the earlier ones did not.
#include <algorithm>
#include <cmath>
#include <utility>

#include "delta/allocation/flight_allocation.hpp"

namespace delta::allocation {

FlightAllocator::FlightAllocator(int n) : slsqp_(n) {}

void FlightAllocator::Reset() {
  last_good_.reset();
  seed_phi_.reset();
}

void FlightAllocator::SeedVectoring(const Eigen::VectorXd& phi) {
  seed_phi_ = phi.unaryExpr([](double a) { return std::remainder(a, 2.0 * M_PI); });
}

AllocationResult FlightAllocator::Solve(const model::RotorGeometry& g, const Wrench& w) {
  // A seed gives the directions only; the thrusts of the seed are the zero-tilt solution's.
  const std::optional<Eigen::VectorXd> seed = std::exchange(seed_phi_, std::nullopt);
  std::optional<Eigen::VectorXd> seed_lambda;
  if (seed) seed_lambda = SolveFlightLinear(g, w).lambda.cwiseMax(1e-3);
  const Eigen::VectorXd* warm_l = seed ? &*seed_lambda : last_good_ ? &last_good_->lambda : nullptr;
  const Eigen::VectorXd* warm_p = seed ? &*seed : last_good_ ? &last_good_->phi : nullptr;
  AllocationResult fast = SolveFlightSequential(g, w, warm_l, warm_p);
  if (fast.ok) {
    last_good_ = fast;
    return fast;
  }
  const AllocationResult linear = SolveFlightLinear(g, w);
  AllocationResult sq = slsqp_.Solve(g, w, warm_l ? *warm_l : linear.lambda, warm_p ? *warm_p : linear.phi);
  if (sq.ok) {
    sq.reason = "fast stage failed: " + fast.reason;
    last_good_ = sq;
    return sq;
  }
  const std::string why = "fast: " + fast.reason + "; " + sq.reason;
  // The linear stage is usable only if it respects the actuator limits.
  bool linear_within_limits = linear.lambda.allFinite() && linear.phi.allFinite();
  for (int i = 0; i < g.n && linear_within_limits; ++i) linear_within_limits = linear.lambda[i] <= g.max_thrust_N[i];
  if (linear_within_limits && !sq.infeasible) {
    AllocationResult r = linear;
    r.reason = why + "; using the zero-tilt linear allocation (approximate)";
    return r;
  }
  if (last_good_) {
    AllocationResult r = *last_good_;
    r.stage = Stage::kLastGood;
    r.ok = false;
    r.infeasible = sq.infeasible;
    r.reason = why + "; holding the last good command";
    r.residual = (model::WrenchAtCog(g, r.lambda, r.phi) - w).norm();
    return r;
  }
  // Nothing good yet: the SLSQP iterate clipped to the bounds, flagged, never NaN.
  AllocationResult r = sq.lambda.allFinite() && sq.phi.allFinite() ? sq : linear;
  for (int i = 0; i < g.n; ++i) {
    r.lambda[i] = std::isfinite(r.lambda[i]) ? std::clamp(r.lambda[i], 0.0, g.max_thrust_N[i]) : 0.0;
    r.phi[i] = std::isfinite(r.phi[i]) ? std::clamp(r.phi[i], g.phi_lower, g.phi_upper) : 0.0;
  }
  r.stage = Stage::kLastGood;
  r.ok = false;
  r.infeasible = true;
  r.reason = why + "; no good command yet: clipped to the actuator limits";
  r.residual = (model::WrenchAtCog(g, r.lambda, r.phi) - w).norm();
  return r;
}

}  // namespace delta::allocation
