#pragma once
// What every allocation stage returns.
#include <string>

#include <Eigen/Core>

namespace delta::allocation {

// In the order of the IDL's SolverStage (allocation_messages.hpp converts by value).
enum class Stage { kNone, kFast, kSlsqp, kLinear, kLastGood, kEased };
const char* StageName(Stage s);

struct AllocationResult {
  bool ok = false;          // constraints met within tolerance
  bool infeasible = false;  // the target cannot be met within the actuator limits
  Stage stage = Stage::kNone;
  std::string reason;         // why this stage (and not an earlier one) produced the result
  Eigen::VectorXd lambda;     // thrusts, N
  Eigen::VectorXd phi;        // vectoring angles, rad
  Eigen::VectorXd tau_joint;  // joint torques, Nm (ground; empty in flight)
  Eigen::Vector3d contact_force = Eigen::Vector3d::Zero();  // CoG frame (ground)
  int iterations = 0;                                       // solver iterations (or NLopt evaluations)
  double residual = 0.0;                                    // norm of the violated equalities at the result
  double max_violation = 0.0;                               // largest inequality violation (ground)
  unsigned saturated_mask = 0;                              // bit i: rotor i at a thrust bound
  double torque_scale = 1.0;  // ground: the share of the demanded torque the command meets (< 1: eased)
};

}  // namespace delta::allocation
