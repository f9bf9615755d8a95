#pragma once
// Forward kinematics of the link chain for joint angles q and vectoring angles phi, the mass
// properties of the current shape, and the CoG frame of the paper:
//   R_CB = Ry(pitch_des) Rx(roll_des)   (the desired roll/pitch removed from the baselink).
// Frames: {B} baselink link frame (kinematic root), {L_i} link frames, {C} CoG frame.
// Pinocchio-style: the description is immutable, Kinematics is the preallocated workspace.
#include <vector>

#include <Eigen/Geometry>

#include "delta/model/robot_description.hpp"

namespace delta::model {

struct Kinematics {
  explicit Kinematics(const RobotDescription& d);

  // Inputs of the last ComputeKinematics call.
  Eigen::VectorXd q;                       // joint angles (N-1)
  Eigen::VectorXd phi;                     // vectoring angles (N)
  double roll_des = 0.0, pitch_des = 0.0;  // NaN when the frame was given as R_CB

  // Link frames in {B}.
  std::vector<Eigen::Isometry3d> X_BL;
  double mass_kg = 0.0;
  Eigen::Vector3d p_BCo_B = Eigen::Vector3d::Zero();  // CoG in {B}
  Eigen::Matrix3d R_CB = Eigen::Matrix3d::Identity();

  // In the CoG frame {C} (origin at the CoG).
  std::vector<Eigen::Matrix3d> R_CL;              // link orientations
  std::vector<Eigen::Vector3d> p_CL_C;            // link origins
  std::vector<Eigen::Vector3d> p_CRotor_C;        // rotor (gimbal axis) positions
  std::vector<Eigen::Vector3d> u_C;               // unit thrust directions
  std::vector<Eigen::Vector3d> du_dphi_C;         // d u_C / d phi_i
  Eigen::Matrix3d I_C = Eigen::Matrix3d::Zero();  // inertia about the CoG, {C} axes
  std::vector<Eigen::Vector3d> p_CBodyCom_C;      // every rigid body's CoM (segments)
  std::vector<double> body_mass_kg;
  std::vector<int> body_link;  // link each body belongs to
};

// Thrust direction of a rotor in its link frame: u = [sin b, -sin(phi) cos b, cos(phi) cos b].
Eigen::Vector3d RotorDirectionInLink(double tilt_rad, double phi_rad);
Eigen::Vector3d RotorDirectionDerivative(double tilt_rad, double phi_rad);

// Fills `k` for the given shape. Sizes are checked (std::invalid_argument names expected/got).
void ComputeKinematics(const RobotDescription& d, Kinematics& k, const Eigen::VectorXd& q, const Eigen::VectorXd& phi,
                       double roll_des = 0.0, double pitch_des = 0.0);
// The same with any CoG frame orientation R_CB (e.g. a gravity-aligned frame that the Euler
// angles cannot describe near their singularity, as a rolling wheel passes it every half turn).
void ComputeKinematics(const RobotDescription& d, Kinematics& k, const Eigen::VectorXd& q, const Eigen::VectorXd& phi,
                       const Eigen::Matrix3d& R_CB);

// The cross-product matrix: Skew(a) b = a x b.
Eigen::Matrix3d Skew(const Eigen::Vector3d& a);

// R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d RotationFromRpy(double roll, double pitch, double yaw);
// Its inverse: (roll, pitch, yaw) with pitch in [-pi/2, pi/2] (ill-defined roll and yaw at +-pi/2).
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R);
// Standing on the frames, R_WB = Rz(yaw) Ry(pitch) Rx(pi/2) (nearly): (pitch, yaw) with pitch over the
// whole turn, which RpyFromRotation folds into [-pi/2, pi/2] by flipping roll and yaw. The yaw is
// the heading of the links' plane (its normal is -y of the heading), the pitch the rest.
Eigen::Vector2d StandingPitchYaw(const Eigen::Matrix3d& R_WB);

}  // namespace delta::model
