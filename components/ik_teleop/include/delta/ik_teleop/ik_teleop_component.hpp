#pragma once
// IK/teleop component: end-effector targets and the operator's sticks become whole-body IK
// setpoints for the mode supervisor (ik::ManipulationPlanner), at 100 Hz while manipulating:
// standing on an end link (joints and the baselink's pitch and yaw) or hovering (CoG and yaw,
// the shape held). The supervisor decides whether to follow them; this component only proposes.
// Sticks (teleop, dead-man held): linear x forward and z up of the end effector at
// teleop.speed_mps, angular z the yaw at teleop.yaw_rate_radps; released, the target holds; a
// teleop stream silent for 0.5 s counts as released.
//
// inputs:  state (delta/robot_state, 200 ms), mode (delta/mode/state), setpoint (delta/setpoint:
//          the baselink reference it starts from), teleop (delta/teleop, 0.5 s), ee_target
//          (delta/ee_target: position or velocity, contact plane or world; answered on ik/status)
// outputs: manipulation (delta/manipulation/setpoint), status (delta/ik/status)
// params:  robot_description, ee_speed_mps, teleop.speed_mps, teleop.yaw_rate_radps,
//          joint_rate_radps, pitch_rate_radps, velocity_timeout_s, plane_tolerance_m,
//          ik.tolerance_m, ik.joint_lower_rad, ik.joint_upper_rad, flight.ee_link (1-based)
#include <memory>

#include "delta/ik/manipulation_planner.hpp"
#include "delta/runtime/component.hpp"

namespace delta::ik_teleop {

class IkTeleopComponent final : public runtime::Component {
 public:
  void Declare(runtime::Declarations& d) override;
  void Configure() override;

 private:
  runtime::StepStatus Tick(const runtime::TickContext& ctx);
  ik::RobotView View(runtime::Time now) const;
  void PublishStatus(runtime::Time now, bool changed);

  runtime::InputPort<msg::RobotState>* state_ = nullptr;
  runtime::InputPort<msg::ModeState>* mode_ = nullptr;
  runtime::InputPort<msg::PoseSetpoint>* reference_ = nullptr;
  runtime::InputPort<msg::TeleopCommand>* teleop_ = nullptr;
  runtime::InputPort<msg::EndEffectorTarget>* target_ = nullptr;
  runtime::OutputPort<msg::ManipulationSetpoint>* manipulation_ = nullptr;
  runtime::OutputPort<msg::IkStatus>* status_ = nullptr;
  runtime::Param<std::string> robot_;
  runtime::Param<double> ee_speed_, teleop_speed_, teleop_yaw_rate_, joint_rate_, pitch_rate_, velocity_timeout_,
      plane_tolerance_, ik_tolerance_, max_yaw_lead_;
  runtime::Param<std::vector<double>> joint_lower_, joint_upper_;
  runtime::Param<std::string> ee_point_;
  runtime::Param<int64_t> flight_ee_link_;

  std::unique_ptr<model::RobotDescription> desc_;
  std::unique_ptr<ik::ManipulationPlanner> planner_;
  std::string last_reason_;
  int ticks_since_status_ = 0;
};

}  // namespace delta::ik_teleop
