#pragma once
// The paper's flight control law (section "Flight Control"), as a pure function of state,
// reference and model: position PID -> force at the CoG, attitude PID -> torque, in the CoG frame,
// with the current shape's mass and inertia:
//   f_des = m R_WC^T (a_ff + PID(e_r) + g e_z), its world-vertical part at least min_lift_fraction g
//   tau_des = I (PID(e_R) with e_w = w_des - w) + w x I w
#include <limits>

#include <Eigen/Geometry>

#include "delta/control/pid.hpp"

namespace delta::control {

struct FlightGains {
  PidGains position;  // world xyz
  PidGains attitude;  // CoG-frame roll, pitch, yaw
};

// Defaults from the original platform's RollingControl.yaml (real robot).
FlightGains DefaultFlightGains();

struct FlightReference {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero(), v_W = Eigen::Vector3d::Zero(), a_W = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double yaw_rate = 0.0, yaw_acc = 0.0;  // feed-forward, about world z
};

struct FlightStateInput {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero(), v_W = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WC = Eigen::Matrix3d::Identity();
  Eigen::Vector3d w_C = Eigen::Vector3d::Zero();
};

class FlightController {
 public:
  // Target wrench [f; tau] in the CoG frame. The world-vertical acceleration target is raised to
  // min_lift_fraction g when the PID asks for less (`lift_bounded` says so): a multirotor cannot
  // pull itself down, and asking it to makes the allocator turn the rotors over.
  Eigen::Matrix<double, 6, 1> Update(const FlightGains& g, const FlightStateInput& s, const FlightReference& r,
                                     double mass_kg, const Eigen::Matrix3d& I_C, double gravity, double dt,
                                     bool integrate,
                                     double min_lift_fraction = -std::numeric_limits<double>::infinity(),
                                     bool* lift_bounded = nullptr);
  void Reset();
  // Attitude error of the CoG frame against R_des = Rz(yaw): vee(R_des^T R - R^T R_des) / 2
  // with the sign that a positive gain corrects.
  static Eigen::Vector3d AttitudeError(const Eigen::Matrix3d& R_WC, double yaw_des);

 private:
  Pid3 position_, attitude_;
};

}  // namespace delta::control
