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
// down, fly (lying after down: takes off); locomotion|manipulation set the motion flag (roll is
// refused in MANIPULATION). Ground failsafes stop the motors (the frames carry the robot).
//
// inputs:  state (delta/robot_state), imu (delta/imu: touchdown while force landing), flight (delta/flight/command),
//          request (delta/mode/command), trajectory (delta/trajectory: followed while hovering), battery
//          (delta/battery), teleop (delta/teleop: velocity and yaw rate of the reference while the dead-man is held),
//          board_status (delta/spinal/status: pre-arm check of the board link)
// outputs: board (delta/spinal/command), setpoint (delta/setpoint), mode (delta/mode/state)
#include <chrono>
#include <memory>

#include "delta/model/robot_description.hpp"
#include "delta/runtime/component.hpp"
#include "delta/supervision/board_arm_state.hpp"
#include "delta/supervision/command_blend.hpp"
#include "delta/supervision/flight_state_machine.hpp"
#include "delta/supervision/ground_mode_machine.hpp"
#include "delta/supervision/pre_arm_checks.hpp"

namespace delta::mode_supervisor {

class ModeSupervisorComponent final : public runtime::Component {
 public:
  void Declare(runtime::Declarations& d) override;
  void Configure() override;

 private:
  runtime::StepStatus Tick(const runtime::TickContext& ctx);
  supervision::SupervisorInputs ReadInputs(const runtime::TickContext& ctx);
  // Handles one request; false and `error` when refused.
  bool HandleRequest(double t, const supervision::SupervisorInputs& in, const msg::ModeCommand& r, std::string* error);
  bool SetJointTargets(const msg::ModeCommand& r, std::string* error);
  void PublishBoardCommand(const runtime::TickContext& ctx);
  runtime::InputPort<msg::RobotState>* state_ = nullptr;
  runtime::InputPort<msg::ImuSample>* imu_ = nullptr;
  runtime::InputPort<msg::ActuatorCommand>* flight_ = nullptr;
  runtime::InputPort<msg::ModeCommand>* request_ = nullptr;
  runtime::InputPort<msg::PoseSetpoint>* trajectory_ = nullptr;
  runtime::InputPort<msg::BatteryState>* battery_ = nullptr;
  runtime::InputPort<msg::TeleopCommand>* teleop_ = nullptr;
  runtime::InputPort<msg::ActuatorCommand>* ground_ = nullptr;
  runtime::InputPort<msg::BoardStatus>* board_status_ = nullptr;
  supervision::PreArmInputs PreArm(const runtime::TickContext& ctx, const supervision::SupervisorInputs& in) const;
  runtime::OutputPort<msg::ActuatorCommand>* board_ = nullptr;
  runtime::OutputPort<msg::PoseSetpoint>* setpoint_ = nullptr;
  runtime::OutputPort<msg::ModeState>* mode_ = nullptr;
  runtime::Param<double> takeoff_height_m_, climb_speed_mps_, goto_speed_mps_, low_voltage_V_, low_duration_s_,
      teleop_speed_mps_, teleop_yaw_rate_radps_;
  runtime::Param<std::string> robot_;
  std::unique_ptr<model::RobotDescription> desc_;
  std::unique_ptr<supervision::FlightStateMachine> sm_;
  std::vector<double> joint_targets_;  // empty: joints stay where they are
  double low_since_s_ = -1.0;
  // Consecutive allocator results from a fallback stage; 10 (0.1 s at 100 Hz) force-land.
  static constexpr int kMaxFailedAllocations = 10;
  static constexpr double kJointLimitTolerance_rad = 1e-4;
  static constexpr double kNearlyLyingRad = 0.35;  // DOWN: the frames are about to take the robot
  int failed_allocations_ = 0, failed_ground_allocations_ = 0;
  std::string trajectory_error_, teleop_error_;
  void HandleTeleop(const runtime::TickContext& ctx);
  // Ground modes: the ground allocator's command to the board and the baselink reference of the
  // ground mode machine; a hand-over between allocators is blended (no thrust jump).
  bool HandleGroundRequest(double t, const supervision::SupervisorInputs& in, const msg::ModeCommand& r,
                           std::string* error);
  void SuperviseGround(double t, const supervision::SupervisorInputs& in, const runtime::TickContext& ctx);
  Eigen::Matrix3d MeasuredAttitude() const;
  std::unique_ptr<supervision::GroundModeMachine> gm_;
  std::unique_ptr<supervision::CommandBlend> blend_;
  bool ground_failsafe_ = false;
  delta_msg_MotionMode motion_mode_ = delta_msg_MM_LOCOMOTION;
  std::string ground_failsafe_reason_;
  runtime::Param<double> stand_duration_s_, max_pitch_rate_, max_yaw_rate_, handover_s_;
  runtime::Param<std::string> stand_profile_;
  // Start-up: no board command until the board's state is known (bridge status) or this long.
  bool BoardKnownAtStartUp(const runtime::TickContext& ctx, const supervision::SupervisorInputs& in);
  static constexpr std::chrono::milliseconds kStartUpWait{1000};
  static constexpr double kOnFramesTiltRad = 0.8;
  bool board_adopted_ = false, ticked_ = false;
  runtime::Time first_tick_{};
  uint32_t last_request_id_ = 0;
  bool last_accepted_ = true;
  std::string last_error_;
};

}  // namespace delta::mode_supervisor
