#pragma once
// Flight control allocation (paper eqs. aerial_mode_cost_function..wrench_constraint with
// w_des = [f_des; tau_des]): minimise sum(lambda^2) subject to Q(phi) lambda = w_des and
// 0 <= lambda <= lambda_max, over thrusts lambda and vectoring angles phi.
//
// Solvers:
//  - SolveFlightSequential: exact, fast. Per-rotor force-plane vectors v_i (lambda_i cos b_i =
//    |v_i|) with the tilt component linearised at the previous iterate (|v| ~ n.v); each
//    iteration is one weighted least-norm solve; its fixed point satisfies the exact equations.
//  - FlightSlsqp: NLopt LD_SLSQP with analytic gradients, the reference.
//  - SolveFlightLinear: the zero-tilt linear allocation (an approximation: applied to the tilted
//    rotors it leaves a wrench error, reported as the residual).
//  - FlightAllocator: the fallback chain fast -> SLSQP -> linear -> last good command.
#include <memory>
#include <optional>

#include "delta/allocation/result.hpp"
#include "delta/model/rotor_geometry.hpp"

namespace delta::allocation {

using Wrench = Eigen::Matrix<double, 6, 1>;

struct SequentialOptions {
  int max_iterations = 30;
  double tolerance = 1e-10;  // on the wrench residual, N and Nm
};

// `warm_phi` (size n) seeds the vectoring directions and the branch; nullptr = cold start from
// the zero-tilt solution.
AllocationResult SolveFlightSequential(const model::RotorGeometry& g, const Wrench& w,
                                       const Eigen::VectorXd* warm_lambda, const Eigen::VectorXd* warm_phi,
                                       const SequentialOptions& o = {});

AllocationResult SolveFlightLinear(const model::RotorGeometry& g, const Wrench& w);

struct SlsqpOptions {
  double xtol_rel = 1e-10;
  double constraint_tol = 1e-9;
  int max_evaluations = 500;
  double max_time_s = 0.005;  // safety cap only; hitting it is reported as a failure
};

class FlightSlsqp {
 public:
  explicit FlightSlsqp(int n_rotors);
  ~FlightSlsqp();
  AllocationResult Solve(const model::RotorGeometry& g, const Wrench& w, const Eigen::VectorXd& lambda0,
                         const Eigen::VectorXd& phi0, const SlsqpOptions& o = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Fallback chain; keeps the warm start and the last good command between calls.
class FlightAllocator {
 public:
  explicit FlightAllocator(int n_rotors);
  AllocationResult Solve(const model::RotorGeometry& g, const Wrench& w);
  void Reset();
  // The next solve starts from these vectoring angles (modulo 2 pi; e.g. the measured ones when
  // the allocator takes control) instead of its last result, so that it works on the branch the
  // gimbals are on. Not a command: the last good result stays the fallback.
  void SeedVectoring(const Eigen::VectorXd& phi);

 private:
  FlightSlsqp slsqp_;
  std::optional<AllocationResult> last_good_;
  std::optional<Eigen::VectorXd> seed_phi_;
};

// Maps an angle to the equivalent closest to `reference` (continuity of the gimbal command).
double Unwrap(double angle, double reference);

}  // namespace delta::allocation
