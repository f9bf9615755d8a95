// The ground fallback chain behind GroundAllocator: the fast SQP -> SLSQP (formulation (ii)) ->
// other starts (the last good vectoring, gimbals turned over) -> the last good command, never
// NaN, each result saying which stage produced it and why.
#include <cmath>

#include "delta/allocation/ground_allocation.hpp"

namespace delta::allocation {

GroundAllocator::GroundAllocator(int n) : slsqp_(n, GroundFormulation::kSubstitutedContactForce) {}

// Both local solvers start from the gimbals where they are, and may end there in a local
// minimum with the push of a manipulating robot still growing: door_open seed 7, pushing the
// door's handle, had rotors 2 and 3 near the lower end of their widened range; the local solvers
// failed, while from rotor 3 turned over by pi the same pose could take 2.6 times the push (2.8
// with rotor 2 too). Tried in turn: the last good command's vectoring (a gimbal on its way there
// keeps its course), then each gimbal alone turned over by pi (if that stays in its range) with
// the fast solver; the cheapest solution wins. Every subset turned over at once also gave 21 of
// door-open seeds 1-24, but lost seed 2 to a double flip.
AllocationResult GroundAllocator::SolveElsewhere(const GroundProblem& p, const Eigen::VectorXd& lambda0,
                                                 const Eigen::VectorXd& phi0) {
  Eigen::VectorXd lower, upper;
  VectoringRange(p, lower, upper);
  AllocationResult best;
  double best_cost = INFINITY;
  auto keep = [&](const AllocationResult& r) {
    if (!r.ok) return;
    const double c = GroundCost(p, r.lambda, r.phi, r.tau_joint);
    if (c < best_cost) best = r, best_cost = c;
  };
  if (last_good_) {
    AllocationResult r = fast_.Solve(p, lambda0, last_good_->phi);
    keep(r.ok ? r : slsqp_.Solve(p, lambda0, last_good_->phi));
  }
  for (int i = 0; i < p.n; ++i) {
    Eigen::VectorXd start = phi0;
    start[i] += phi0[i] - lower[i] < upper[i] - phi0[i] ? M_PI : -M_PI;
    if (start[i] >= lower[i] && start[i] <= upper[i]) keep(fast_.Solve(p, lambda0, start));
  }
  return best;
}

// No start meets the torque the attitude law asks: rather than hold a command made for another
// pose, meet as much of it as the limits allow (as a flight mixer desaturates). door_open: at the
// door's stop the robot, still turning with the door, is stopped by the handle, the damping asks
// for a torque beyond the friction cone, and the held command ended in the supervisor's failsafe
// (seeds 38, 80, 113, 119, 127; eased, 38 and 113 stand and seeds 1-144 give 132 against 130).
// Halving steps, each by the fast solver then SLSQP; the attitude law stops integrating meanwhile.
AllocationResult GroundAllocator::SolveWithLessTorque(const GroundProblem& p, const Eigen::VectorXd& lambda0,
                                                      const Eigen::VectorXd& phi0) {
  GroundProblem eased = p;  // one copy of the blocks for the three steps
  for (const double scale : {0.5, 0.25, 0.0}) {
    SetDemandedTorque(eased, scale * p.tau_des);
    AllocationResult r = fast_.Solve(eased, lambda0, phi0);
    if (!r.ok) r = slsqp_.Solve(eased, lambda0, phi0);
    if (r.ok) {
      r.torque_scale = scale;
      r.stage = Stage::kEased;
      return r;
    }
  }
  return {};
}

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
  if (AllocationResult turned = SolveElsewhere(p, lambda0, phi0); turned.ok) {
    turned.reason = "from the gimbals where they are: fast: " + fast.reason + "; " + sq.reason +
                    "; solved from the last good vectoring or gimbals turned over";
    last_good_ = turned;
    return turned;
  }
  if (AllocationResult eased = SolveWithLessTorque(p, lambda0, phi0); eased.ok) {
    eased.reason = "torque eased to " + std::to_string(static_cast<int>(100.0 * eased.torque_scale)) +
                   " %: no start meets the demanded torque (fast: " + fast.reason + "; " + sq.reason + ")";
    last_good_ = eased;
    return eased;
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
