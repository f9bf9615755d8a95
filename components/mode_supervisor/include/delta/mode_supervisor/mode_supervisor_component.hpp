#pragma once
// Mode supervisor component: the only writer of the board command. It runs the flight state
// machine on requests (delta/mode/command), forwards the flight allocator's command only while
// flying, publishes the position reference and the latched mode state with the reason of the
// last transition. Failsafes: estimator unhealthy or the allocator's command stale while flying
// -> FORCE_LANDING (the command stream to the board stops, so the bridge and the board land).
//
// inputs:  state (delta/robot_state), imu (delta/imu: touchdown while force landing), flight (delta/flight/command), request (delta/mode/command)
// outputs: board (delta/spinal/command), setpoint (delta/setpoint), mode (delta/mode/state)
#include "delta/mode_supervisor/flight_state_machine.hpp"
#include "delta/runtime/component.hpp"

namespace delta::supervisor {

class ModeSupervisorComponent final : public runtime::Component {
 public:
  void Declare(runtime::Declarations& d) override;
  void Configure() override;

 private:
  runtime::StepStatus Tick(const runtime::TickContext& ctx);
  runtime::InputPort<msg::RobotState>* state_ = nullptr;
  runtime::InputPort<msg::ImuSample>* imu_ = nullptr;
  runtime::InputPort<msg::ActuatorCommand>* flight_ = nullptr;
  runtime::InputPort<msg::ModeCommand>* request_ = nullptr;
  runtime::OutputPort<msg::ActuatorCommand>* board_ = nullptr;
  runtime::OutputPort<msg::PoseSetpoint>* setpoint_ = nullptr;
  runtime::OutputPort<msg::ModeState>* mode_ = nullptr;
  runtime::Param<double> takeoff_height_m_;
  std::unique_ptr<FlightStateMachine> sm_;
  uint32_t last_request_id_ = 0;
  bool last_accepted_ = true;
  std::string last_error_;
};

}  // namespace delta::supervisor
