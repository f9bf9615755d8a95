#pragma once
// Whole-body inverse kinematics on the ground (paper, section "Inverse Kinematics"): the robot
// stands on the arc of an end link in the vertical plane of its links; the unknowns are the
// pitch psi of the contacting link about the rolling axis and the joint angles q; the target is
// the end effector's position in that plane. Rolling without slip moves the arc's centre by
// -r dpsi, so the end effector moves by
//   dp = Perp(p - c) dpsi + J_q dq       (c: the contact point; J_q with the contacting link held)
// which is the paper's [J_theta J_q] with the rolling term (model::ComputeRollingJacobian gives
// the same, cross-checked in the tests).
//
// Where the original takes one undamped pseudo-inverse step per cycle and drops the whole step
// if one joint would leave its range, this solves to convergence with damped least squares
// (Levenberg-Marquardt damping), the joint limits and the contact's arc span as bounds
// (a variable that would cross its bound is clamped there and the rest of the step is
// redistributed over the others), and says why when a target cannot be reached.
//
// Frames: the ground plane P has x forward along the rolling direction, z up, and its origin at
// the contact point of the anchor state (SetAnchor, at the entry into manipulation).
#include <string>

#include <Eigen/Core>

#include "delta/ik/planar_chain.hpp"

namespace delta::ik {

struct GroundIkState {
  double psi_rad = 0.0;  // the contacting link's angle in P (CCW from x, towards z)
  VarVector q;           // joint angles
};

struct GroundIkConfig {
  double tolerance_m = 1e-4;  // converged when the end effector is this close to the target
  int max_iterations = 40;
  double damping = 1e-3;             // initial Levenberg-Marquardt damping (rad-scaled)
  double max_step_rad = 0.25;        // per iteration, on every variable
  Eigen::VectorXd q_lower, q_upper;  // joint range for manipulation (empty: the description's)
  double arc_margin_rad = 0.05;      // the contact stays this far inside its arc's span
  double floor_clearance_m = 0.01;   // the other links' arcs and free ends stay above the floor
  // When the descent from the start ends in a local minimum (a bound or the floor in the way),
  // it starts again from fixed spread-out states, nearest first: deterministic.
  bool restarts = true;
  EePoint ee_point = EePoint::kFreeEnd;  // which point of the end link the target is for
};

struct GroundIkResult {
  bool ok = false;
  GroundIkState state;
  double residual_m = 0.0;
  int iterations = 0;
  std::string reason;  // why not, when !ok
};

class GroundIk {
 public:
  // Contact on `contact_link`, end effector at `config.ee_point` of `ee_link` (both end links).
  // Throws std::invalid_argument for a contact on a middle link, equal links or a bad range.
  GroundIk(const PlanarChain& chain, int contact_link, int ee_link, GroundIkConfig config = {});

  // P's origin: the contact point of `s`.
  void SetAnchor(const GroundIkState& s);

  Eigen::Vector2d EndEffector(const GroundIkState& s) const;
  Eigen::Vector2d ContactPoint(const GroundIkState& s) const;
  // d EndEffector / d [psi, q] (2 x (1 + joints)).
  SmallMatrix Jacobian(const GroundIkState& s) const;

  // The state from the baselink's pitch (R_WB = Rz(yaw) Ry(pitch) Rx(pi/2) standing) and back.
  GroundIkState FromBaselinkPitch(double pitch_rad, const Eigen::VectorXd& q) const;
  double BaselinkPitch(const GroundIkState& s) const;

  // "" if `s` keeps the contact on its arc (with the margin), the joints in range and the other
  // links off the floor; otherwise what is wrong.
  std::string CheckState(const GroundIkState& s) const;

  // From `start`, the state that puts the end effector on `target_P`. Refuses non-finite input.
  GroundIkResult Solve(const GroundIkState& start, const Eigen::Vector2d& target_P) const;
  // One descent from `start` (no restarts).
  GroundIkResult Descend(const GroundIkState& start, const Eigen::Vector2d& target_P) const;

  // Height above the floor clearance of each link's lowest point (arcs of the other links, free
  // ends of all): negative where a link would touch the floor.
  VarVector Clearances(const GroundIkState& s) const;
  // The nearest state within the bounds (a measured joint a little past its limit).
  GroundIkState WithinBounds(const GroundIkState& s) const;
  // The bounds of [psi, q]: the contact's arc span and the joint range.
  void Bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) const;

  const GroundIkConfig& config() const { return config_; }
  int contact_link() const { return contact_; }
  int ee_link() const { return ee_; }

 private:
  struct Frame;  // the chain placed in P for one state
  Frame Place(const GroundIkState& s) const;
  VarVector Step(const SmallMatrix& A, const VarVector& b, const VarVector& lo, const VarVector& hi,
                 double lambda) const;
  // The step for the target error `e`, with the clearances of links predicted to cross the floor
  // added as rows (an active set, rebuilt every iteration).
  VarVector ConstrainedStep(const VarVector& x, const SmallMatrix& J, const Eigen::Vector2d& e, const VarVector& lo,
                            const VarVector& hi, double lambda) const;

  const PlanarChain& chain_;
  int contact_, ee_;
  GroundIkConfig config_;
  double psi_lo_ = 0.0, psi_hi_ = 0.0;  // the arc's span as a range of psi
  double anchor_psi_ = 0.0, anchor_x_ = 0.0;
  Eigen::Vector2d ee_point_L_;  // in the end-effector link's (x, y)
};

}  // namespace delta::ik
