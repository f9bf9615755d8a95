#pragma once
// The manipulation layer between the operator and the supervisor: end-effector targets
// (position or velocity) and teleop sticks become a moving end-effector command, approached at a
// configured speed whatever the message rate (the original moved 5 mm per joystick message), and
// the whole-body IK turns it into joint targets and a baselink pitch/yaw reference on the ground,
// or a CoG position, yaw and the held joints in flight. Targets out of reach, out of the links'
// plane or not finite are refused with the reason, never clamped; joint and pitch rates are
// limited by scaling the step (the end effector lags, its path is kept).
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "delta/core/time.hpp"
#include "delta/ik/ground_ik.hpp"
#include "delta/model/kinematics.hpp"

namespace delta::ik {

enum class Domain { kNone, kGround, kFlight };

// What the planner needs of the robot state and the mode.
struct RobotView {
  bool valid = false;
  Eigen::VectorXd q;
  double baselink_pitch_rad = 0.0, yaw_rad = 0.0;  // the supervisor's reference (entry)
  double measured_pitch_rad = NAN;                 // the estimate (NaN: unknown)
  double measured_yaw_rad = NAN;                   // ground: the links' plane's heading (NaN: unknown)
  bool contact_valid = false;
  int contact_link = -1;
  Eigen::Vector3d contact_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();
  bool manipulation = false;  // the supervisor's motion flag
  bool standing = false;      // armed on the ground, standing or rolling
  bool hovering = false;
};

struct EeRequest {
  uint32_t id = 0;
  bool velocity = false;     // false: position
  bool world_frame = false;  // false: the contact plane (x forward, z up, origin: the entry contact)
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  std::optional<double> yaw_rad;  // flight
};

struct TeleopView {
  bool fresh = false;  // received within the teleop timeout
  bool deadman = false;
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();  // normalised -1..1
  double yaw = 0.0;                                  // normalised -1..1
};

struct PlannerConfig {
  double ee_speed_mps = 0.05;      // approach speed of a position target
  double teleop_speed_mps = 0.05;  // end-effector speed at full stick
  double yaw_rate_radps = 0.3;     // yaw rate at full stick
  // Ground: the heading reference leads the robot's by at most this (a stick held against an
  // obstacle, a door, builds the yaw torque up to this error and no further; it does not wind
  // the reference up to a spin when the obstacle gives way).
  double max_yaw_lead_rad = 0.3;
  double joint_rate_radps = 0.1755;  // the servos' speed
  double pitch_rate_radps = 0.3;     // the baselink's
  double velocity_timeout_s = 0.5;   // a velocity target ends after this silence
  double plane_tolerance_m = 0.02;   // a world target may lie this far out of the links' plane
  // The robot settles a little off its commands (the pitch under the ground controller, the
  // servos under load): that offset, low-passed with this time constant, is added to the
  // commands so that the end effector lands where the IK puts it (0: off).
  double bias_time_constant_s = 1.0;
  double max_bias_rad = 0.15;
  int flight_ee_link = -1;  // in flight: whose free end (-1: the last link)
  GroundIkConfig ik;
};

struct PlannerSetpoint {
  Domain domain = Domain::kNone;
  Eigen::VectorXd q;
  double baselink_pitch_rad = 0.0, pitch_rate_radps = 0.0;
  double yaw_rad = 0.0, yaw_rate_radps = 0.0;
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();
};

struct PlannerStatus {
  uint32_t target_id = 0;
  bool active = false, accepted = false;
  std::string reason = "not manipulating";
  bool world_frame = false;
  Eigen::Vector3d goal = Eigen::Vector3d::Zero(), command = Eigen::Vector3d::Zero();
  double residual_m = 0.0;
  int iterations = 0;
};

class ManipulationPlanner {
 public:
  ManipulationPlanner(const model::RobotDescription& d, PlannerConfig config);

  // Taken at the next Step (which has the robot state to check it against).
  void Request(const EeRequest& r) { pending_ = r; }
  // One control tick; a setpoint while manipulating, none otherwise.
  std::optional<PlannerSetpoint> Step(core::Time now, const RobotView& robot, const TeleopView& teleop);
  const PlannerStatus& status() const { return status_; }
  Domain domain() const { return domain_; }

 private:
  void Enter(Domain d, const RobotView& robot);
  void Accept(const EeRequest& r);
  void Refuse(const EeRequest& r, const std::string& why);
  // The end-effector command's motion this tick (plane or world), from teleop, a velocity target
  // or the approach to the goal.
  Eigen::Vector3d Motion(core::Time now, double dt, const TeleopView& teleop);
  std::optional<PlannerSetpoint> GroundStep(core::Time now, double dt, const TeleopView& teleop,
                                            const RobotView& robot);
  std::optional<PlannerSetpoint> FlightStep(core::Time now, double dt, const TeleopView& teleop);
  Eigen::Vector3d ToPlane(const Eigen::Vector3d& p_W) const;
  Eigen::Vector3d FlightEndEffectorOffset();  // in the CoG frame rotated by yaw only

  const model::RobotDescription& desc_;
  PlannerConfig config_;
  PlanarChain chain_;
  std::unique_ptr<GroundIk> ik_;
  model::Kinematics kin_;
  Domain domain_ = Domain::kNone;
  std::optional<EeRequest> pending_;
  PlannerStatus status_;
  GroundIkState state_;      // where the IK has the robot (what it is commanded to reach)
  Eigen::VectorXd bias_;     // [psi, q]: measured minus commanded, low-passed
  GroundIkState commanded_;  // what was sent last
  void UpdateBias(double dt, const RobotView& robot);
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero(), command_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  core::Time velocity_until_{}, last_{};
  bool velocity_mode_ = false;
  Eigen::Vector3d contact0_W_ = Eigen::Vector3d::Zero(), p_WC_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d flight_offset_C_ = Eigen::Vector3d::Zero();  // end effector from the CoG, yaw-rotated frame
  Eigen::VectorXd q_;
  double yaw_ = 0.0, yaw_rate_ = 0.0;
  std::optional<double> yaw_goal_;  // flight: a target's yaw, approached at the yaw rate
};

}  // namespace delta::ik
