#pragma once
// Ground allocation solvers on a GroundProblem:
//  - GroundSlsqp: NLopt LD_SLSQP with analytic gradients, formulation (i) or (ii).
//  - SolveGroundSequential: the fast exact solver for formulation (ii): SQP on (lambda, phi) with
//    the exact Lagrangian Hessian (per-rotor blocks floored to stay convex) and one small dense
//    Goldfarb-Idnani QP per iteration (moment equalities; friction, lift-off, thrust, joint-torque
//    and vectoring-range inequalities). Verified against the exact model before acceptance. A run
//    that fails is repeated with the rotors it left under 1 N held idle (accepted only as a KKT
//    point of the whole problem, else the start of a third run).
//  - GroundAllocator: fallback chain fast -> SLSQP (ii) -> other starts (the last good vectoring,
//    gimbals turned over by pi) -> last good.
#include <memory>
#include <optional>

#include "delta/allocation/flight_allocation.hpp"
#include "delta/allocation/ground_problem.hpp"

namespace delta::allocation {

class GroundSlsqp {
 public:
  GroundSlsqp(int n_rotors, GroundFormulation f);
  ~GroundSlsqp();
  AllocationResult Solve(const GroundProblem& p, const Eigen::VectorXd& lambda0, const Eigen::VectorXd& phi0,
                         const SlsqpOptions& o = {});
  GroundFormulation formulation() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct GroundSequentialOptions {
  int max_iterations = 60;
  double tolerance = 1e-7;  // moment residual (Nm) and constraint violation accepted
};

// The fast solver with its workspace: sized on the first solve (and again if the problem's shape
// changes), so that a solve at the control rate makes no heap allocation in its iterations.
class GroundSequentialSolver {
 public:
  GroundSequentialSolver();
  ~GroundSequentialSolver();
  GroundSequentialSolver(GroundSequentialSolver&&) noexcept;
  GroundSequentialSolver& operator=(GroundSequentialSolver&&) noexcept;
  AllocationResult Solve(const GroundProblem& p, const Eigen::VectorXd& lambda0, const Eigen::VectorXd& phi0,
                         const GroundSequentialOptions& o = {});

 private:
  struct Workspace;
  std::unique_ptr<Workspace> w_;
};

// One solve with a workspace of its own (tests, analyses).
AllocationResult SolveGroundSequential(const GroundProblem& p, const Eigen::VectorXd& lambda0,
                                       const Eigen::VectorXd& phi0, const GroundSequentialOptions& o = {});

class GroundAllocator {
 public:
  explicit GroundAllocator(int n_rotors);
  // `lambda0`/`phi0`: warm start (the previous command, or the current state on entry).
  AllocationResult Solve(const GroundProblem& p, const Eigen::VectorXd& lambda0, const Eigen::VectorXd& phi0);
  void Reset() { last_good_.reset(); }

 private:
  AllocationResult SolveElsewhere(const GroundProblem& p, const Eigen::VectorXd& lambda0, const Eigen::VectorXd& phi0);
  AllocationResult SolveWithLessTorque(const GroundProblem& p, const Eigen::VectorXd& lambda0,
                                       const Eigen::VectorXd& phi0);
  GroundSequentialSolver fast_;
  GroundSlsqp slsqp_;
  std::optional<AllocationResult> last_good_;
};

}  // namespace delta::allocation
