#pragma once
// Mode supervisor component: the only writer of the board command. It runs the flight state
// machine on requests (delta/mode/command), forwards the flight allocator's command only while
// flying, publishes the position reference and the latched mode state with the reason of the
// last transition. Failsafes: estimator unhealthy or the allocator's command stale while flying
// -> FORCE_LANDING (the command stream to the board stops, so the bridge and the board land);
// the board force landing (its failsafe or the bridge's) -> FORCE_LANDING in flight, motors
// stopped on the ground; at start-up no board command until the board's arm state is known, and
// a board found armed (a predecessor died) is force-landed and disarmed at rest;
// battery below battery.low_voltage_V for battery.low_duration_s -> LAND; teleop silent for 0.5 s
// while it has control (dead-man held while hovering) -> LAND.
// Requests: arm, disarm, takeoff, land, force-land, halt, goto x y z [yaw] (hovering), joints
// q1..qN (hovering or on the ground; each within the description's joint limits, else refused);
// on the ground (ground_mode_machine.hpp): stand (from ARM_ON, lying), roll w_pitch [w_yaw],
// down, fly (lying after down: takes off); locomotion|manipulation set the motion flag (manipulation
// standing on an end link or hovering; roll and joints are refused in MANIPULATION, where the
// whole-body IK's setpoints set the joints and the baselink or CoG reference); grasp WIDTH [MASS] |
// joints Q1..QN [MASS] closes the end links on an object (hovering, or on the ground before standing;
// grasp_monitor.hpp) and release opens them (refused while holding in flight: the object would fall).
// Ground failsafes stop the motors (the frames carry the robot).
//
// inputs:  state (delta/robot_state), imu (delta/imu: touchdown while force landing), flight (delta/flight/command),
//          request (delta/mode/command), trajectory (delta/trajectory: followed while hovering), battery
//          (delta/battery), teleop (delta/teleop: velocity and yaw rate of the reference while the dead-man is held),
//          board_status (delta/spinal/status: pre-arm check of the board link), manipulation
//          (delta/manipulation/setpoint: the IK/teleop component's, followed in MANIPULATION), servos
//          (delta/servo/states: the joint loads the grasp is watched by)
// outputs: board (delta/spinal/command), setpoint (delta/setpoint), mode (delta/mode/state), magnet
//          (delta/magnet/command: the end effector's magnet, at the start and on every change)
#include <memory>

#include "delta/runtime/component.hpp"
#include "delta/supervision/supervisor.hpp"

namespace delta::mode_supervisor {

// Ports and parameters around supervision::Supervisor, which decides.
class ModeSupervisorComponent final : public runtime::Component {
 public:
  void Declare(runtime::Declarations& d) override;
  void Configure() override;

 private:
  void DeclareGraspParameters(runtime::Declarations& d);
  runtime::StepStatus Tick(const runtime::TickContext& ctx);
  supervision::SupervisorFrame ReadFrame(runtime::Time now) const;

  runtime::InputPort<msg::RobotState>* state_ = nullptr;
  runtime::InputPort<msg::ManipulationSetpoint>* manipulation_ = nullptr;
  runtime::InputPort<msg::ImuSample>* imu_ = nullptr;
  runtime::InputPort<msg::ActuatorCommand>* flight_ = nullptr;
  runtime::InputPort<msg::ModeCommand>* request_ = nullptr;
  runtime::InputPort<msg::PoseSetpoint>* trajectory_ = nullptr;
  runtime::InputPort<msg::BatteryState>* battery_ = nullptr;
  runtime::InputPort<msg::TeleopCommand>* teleop_ = nullptr;
  runtime::InputPort<msg::ActuatorCommand>* ground_ = nullptr;
  runtime::InputPort<msg::BoardStatus>* board_status_ = nullptr;
  runtime::InputPort<msg::ServoStates>* servos_ = nullptr;
  runtime::OutputPort<msg::ActuatorCommand>* board_ = nullptr;
  runtime::OutputPort<msg::PoseSetpoint>* setpoint_ = nullptr;
  runtime::OutputPort<msg::ModeState>* mode_ = nullptr;
  runtime::OutputPort<msg::MagnetCommand>* magnet_ = nullptr;
  runtime::Param<double> grasp_load_, grasp_hold_s_, grasp_timeout_s_, grasp_squeeze_m_, grasp_mu_, grasp_margin_;
  runtime::Param<double> takeoff_height_m_, climb_speed_mps_, goto_speed_mps_, low_voltage_V_, low_duration_s_,
      teleop_speed_mps_, teleop_yaw_rate_radps_, teleop_roll_pitch_rate_, teleop_roll_yaw_rate_, stand_duration_s_,
      max_pitch_rate_, max_yaw_rate_, fallen_rad_, handover_s_;
  runtime::Param<std::string> robot_, stand_profile_;
  std::unique_ptr<supervision::Supervisor> core_;
};

}  // namespace delta::mode_supervisor
