#pragma once
// The Spinal bridge component: the board's serial link (SpinalLink) on one side, DDS on the other.
//
// inputs:  command (delta/spinal/command, ActuatorCommand from the mode supervisor, max age 200 ms)
// outputs: imu (delta/imu), servo_states (delta/servo/states), battery (delta/battery),
//          status (delta/spinal/status, 10 Hz)
// params:  device, baud, reconnect_period_s, motor/PWM info sent before arming, lockstep (serial I/O in
//          the simulated-time step), device_wait_s (lockstep: how long to wait for the device to appear)
//
// The step publishes what the link decoded and turns the latest command into board frames. A
// stale command while armed makes the bridge send FORCE_LANDING and stop the command stream (the
// board's own 500 ms failsafe is the second line).
#include "delta/runtime/component.hpp"
#include "delta/runtime/stats.hpp"
#include "delta/spinal_bridge/command_frames.hpp"
#include "delta/spinal_bridge/link_report.hpp"
#include "delta/spinal_bridge/spinal_link.hpp"

namespace delta::spinal_bridge {

class SpinalBridgeComponent final : public runtime::Component {
 public:
  SpinalBridgeComponent();
  void Declare(runtime::Declarations& d) override;
  void Configure() override;

 private:
  runtime::StepStatus Tick(const runtime::TickContext& ctx);
  void PublishBoardData(runtime::Time now);
  void ForwardCommand(const runtime::TickContext& ctx);
  void OnStaleCommand(const runtime::TickContext& ctx);
  void MeasureChainLatency(const msg::ActuatorCommand& c, runtime::Time now);
  void NoteFirstCommand(const runtime::TickContext& ctx);
  runtime::StepStatus Report(runtime::Time now);

  runtime::InputPort<msg::ActuatorCommand>* command_ = nullptr;
  runtime::OutputPort<msg::ImuSample>* imu_ = nullptr;
  runtime::OutputPort<msg::ServoStates>* servos_ = nullptr;
  runtime::OutputPort<msg::BatteryState>* battery_ = nullptr;
  runtime::OutputPort<msg::BoardStatus>* status_ = nullptr;
  runtime::Param<std::string> device_;
  runtime::Param<int64_t> baud_;
  runtime::Param<double> reconnect_s_, max_thrust_N_, min_pwm_, max_pwm_, force_landing_thrust_N_, voltage_V_,
      device_wait_s_;
  runtime::Param<std::vector<double>> polynomial_;
  runtime::Param<bool> lockstep_;

  SpinalLink link_;
  std::unique_ptr<CommandFrames> frames_;
  LinkRate rate_;
  BridgeFigures figures_;
  runtime::SampleWindow chain_latency_us_{1000};
  int64_t last_chain_stamp_ns_ = 0;
  int64_t last_status_ns_ = -1'000'000'000;
  bool commanding_ = false;  // a fresh command stream is being forwarded
  bool waiting_for_board_logged_ = false;
  int64_t gap_from_ns_ = 0;  // monotonic: the previous process's exit, or our start
  bool ticked_ = false;
  runtime::Time first_tick_{};
};

}  // namespace delta::spinal_bridge
