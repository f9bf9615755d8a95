#pragma once
// The paper's design analyses. Each writes DIR/metrics.json (and CSV data for the plots) and
// prints a summary; they are tools (they time things), not tests.
#include <string>

#include "delta/model/robot_description.hpp"

namespace delta::analysis {

struct AnalysisOptions {
  std::string out_dir;
  unsigned seed = 1;
  int trials = 1000;
};

// Appendix A: 3..7 links, formulations (i), (ii) and the fast solver, `trials` noisy ground
// problems each. Last printed line: ground3_p99_us=<fast p99 for 3 links>.
int RunAllocBench(const model::RobotDescription& d, const AnalysisOptions& o);

// Propeller-tilt design: maximise w1 tau_min/lambda_max - w2 |theta|^2 with NLopt GN_ISRES on the
// minimum feasible torque of the standard shape (weights 4.0 and 1.0).
int RunTiltDesign(const model::RobotDescription& d, const AnalysisOptions& o);

// Required joint torque over a sweep of shapes and attitudes, in flight and on the ground
// (flight_required_Nm, ground_required_Nm).
int RunJointTorque(const model::RobotDescription& d, const AnalysisOptions& o);

// Maximum graspable mass over shapes (max_payload_kg, mean_solve_ms).
int RunPayload(const model::RobotDescription& d, const AnalysisOptions& o);

// Maximum end-effector force in +x and +y on the ground (max_force_x_N, max_force_y_N).
int RunEndEffectorForce(const model::RobotDescription& d, const AnalysisOptions& o);

// Whole-body IK on the ground: random reachable targets, damped least squares against the NLopt
// SLSQP reference. Last printed lines: ik3_p99_us=<cold p99> and ik3_success=<fraction solved>.
int RunIkBench(const model::RobotDescription& d, const AnalysisOptions& o);

}  // namespace delta::analysis
