#pragma once
// The end links' grasp as the supervisor runs it: there is no gripper, the joint servos close the
// end links on the object (their torque limit, the servo's current limit on the robot, stops
// them on it), and the grasp holds while the joints keep squeezing: each joint's load (signed,
// positive in the joint's positive direction, as the twin reports it) risen towards its closing
// angle by hold_load_frac of stall over what it carried when the closing began.
//   OPEN --Close--> CLOSING --every joint squeezing for hold_s--> HELD
//   CLOSING --at the closing angles unloaded, or timeout--> FAILED (the joints go back open)
//   HELD --load lost for lost_s, or a joint closed past its grip--> FAILED (the object slips out:
//   the model must lose its mass at once, not after a hold time);  any --Release--> OPEN
// Pure: time and the servo states come with each call.
#include <string>

#include <Eigen/Core>

#include "delta/msg/messages.hpp"

namespace delta::supervision {

struct GraspParams {
  double hold_load_frac = 0.25;  // the squeeze (load gained towards closing, of stall) that means contact
  double hold_s = 0.3;           // that long, to count as held
  double lost_s = 0.1;           // the squeeze gone that long: lost
  double timeout_s = 6.0;        // closing for longer fails the grasp
  double reached_rad = 0.02;     // a joint this close to its closing angle has met nothing
};

// What a held object needs of the squeeze: the servos' loads tell the squeeze (each joint's torque
// per newton of it, of stall torque), friction mu on both faces carries the weight, with margin.
// A grip that cannot carry the object's mass fails when it would count as held (before the hand
// lets go), instead of being flown until it slips (measured: 0.6 kg at the twin's squeeze of
// 4.6 N slipped out after the let-go and rolled the robot 0.5 rad).
struct GripCheck {
  Eigen::VectorXd torque_per_N;  // SqueezeTorquePerNewton at the holding shape (empty: no check)
  double stall_torque_Nm = 0.0, friction_mu = 1.0, gravity_mps2 = 9.80665, margin = 2.0;
};

class GraspMonitor {
 public:
  explicit GraspMonitor(GraspParams p = {}) : p_(p) {}

  // Starts closing from `open` (the joints before the grasp) to `close`; `mass_kg` as given.
  void Close(const Eigen::VectorXd& open, const Eigen::VectorXd& close, double mass_kg, double now_s,
             GripCheck grip = {});
  // The joints back open; returns the angles to command.
  const Eigen::VectorXd& Release(const std::string& why);
  // One tick with the latest servo states (`fresh`: within their maximum age).
  void Update(double now_s, const msg::ServoStates& servos, bool fresh);

  delta_msg_GraspState state() const { return state_; }
  bool engaged() const { return state_ == delta_msg_GRASP_CLOSING || state_ == delta_msg_GRASP_HELD; }
  const std::string& status() const { return status_; }
  double mass_kg() const { return state_ == delta_msg_GRASP_HELD ? mass_kg_ : 0.0; }
  // What the joints should be commanded to now (the closing angles, or open after a failure).
  const Eigen::VectorXd& joint_targets() const { return targets_; }

 private:
  // Why the grip cannot carry the object (empty when it can or nothing is checked).
  std::string WeakGrip(const Eigen::VectorXd& squeeze_frac) const;
  void Fail(const std::string& why);

  GraspParams p_;
  delta_msg_GraspState state_ = delta_msg_GRASP_OPEN;
  std::string status_ = "open";
  GripCheck check_;
  Eigen::VectorXd open_, close_, targets_, baseline_, grip_;  // grip_: the joints when it was held
  double mass_kg_ = 0.0, started_s_ = 0.0, loaded_since_s_ = -1.0, unloaded_since_s_ = -1.0;
};

}  // namespace delta::supervision
