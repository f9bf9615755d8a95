#pragma once
// The Spinal bridge component: the board's serial link on one side, DDS on the other.
//
// inputs:  command (delta/spinal/command, ActuatorCommand from the mode supervisor, max age 200 ms)
// outputs: imu (delta/imu), servo_states (delta/servo/states), battery (delta/battery)
// params:  device, baud, reconnect_period_s, motor/PWM info sent before arming, lockstep (serial I/O in
//          the simulated-time step), device_wait_s (lockstep: how long to wait for the device to appear)
//
// The serial port is served by the component's own I/O thread (never by an executor): it opens
// and re-opens the device, negotiates, answers time requests and queues decoded samples; the
// step publishes them and turns the latest command into board frames. A stale command while armed
// makes the bridge send FORCE_LANDING and stop the command stream (the board's own 500 ms
// failsafe is the second line).
#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

#include "delta/runtime/component.hpp"
#include "delta/runtime/stats.hpp"
#include "delta/spinal_bridge/rosserial_host.hpp"
#include "delta/spinal_bridge/serial_port.hpp"

namespace delta::spinal_bridge {

struct LinkCounters {
  uint64_t opens = 0, reconnects = 0, bytes_in = 0, bytes_out = 0, dropped_samples = 0;
};

class SpinalBridgeComponent final : public runtime::Component {
 public:
  SpinalBridgeComponent();
  ~SpinalBridgeComponent() override;
  void Declare(runtime::Declarations& d) override;
  void Configure() override;
  // Lockstep (parameter lockstep: true, with the host in simulated time): the serial I/O runs in
  // the step instead of the I/O thread, exactly the bytes the simulator announced are read, and
  // the bytes written are reported in the acks, so that a run is reproducible.
  void LockstepWait(const std::map<std::string, uint64_t>& expected) override;
  void AddLockstepCounts(std::map<std::string, uint64_t>& written) const override;

 private:
  runtime::StepStatus Tick(const runtime::TickContext& ctx);
  // The tick's second half: the 10 Hz status and the frames queued for the serial port.
  runtime::StepStatus FinishTick(const runtime::TickContext& ctx);
  void IoLoop();
  void Queue(std::vector<uint8_t> frame);
  void SendCommand(const msg::ActuatorCommand& c, const runtime::TickContext& ctx);
  bool waiting_for_board_logged_ = false;
  std::string LinkSummary(runtime::Time now);

  runtime::InputPort<msg::ActuatorCommand>* command_ = nullptr;
  runtime::OutputPort<msg::ImuSample>* imu_ = nullptr;
  runtime::OutputPort<msg::ServoStates>* servos_ = nullptr;
  runtime::OutputPort<msg::BatteryState>* battery_ = nullptr;
  runtime::OutputPort<msg::BoardStatus>* status_ = nullptr;
  int64_t last_status_ns_ = -1'000'000'000;
  uint8_t last_ack_ = 0;
  bool ack_valid_ = false, board_landing_ = false;
  runtime::Param<std::string> device_;
  runtime::Param<int64_t> baud_;
  runtime::Param<double> reconnect_s_, max_thrust_N_, min_pwm_, max_pwm_, force_landing_thrust_N_, voltage_V_,
      device_wait_s_;
  runtime::Param<std::vector<double>> polynomial_;
  runtime::Param<bool> lockstep_;
  SerialPort ls_port_;  // lockstep mode: used on the executor thread only
  std::vector<uint8_t> ls_pending_;
  uint64_t ls_in_ = 0, ls_out_ = 0;
  int io_wake_fd_ = -1;  // eventfd: a frame is waiting in outbox_ (real time)
  void WakeIo();
  int64_t rx_stamp_ns_ = 0;  // receipt time of the bytes being parsed (guarded by host_mu_)
  void LockstepWrite(const std::vector<uint8_t>& bytes);

  std::unique_ptr<RosserialHost> host_;
  std::mutex host_mu_;  // guards host_; taken before mu_ (its handlers take mu_)
  std::mutex mu_;       // guards the queues and the link state
  std::deque<msg::ImuSample> imu_in_;
  std::deque<msg::ServoStates> servo_in_;
  std::deque<msg::BatteryState> battery_in_;
  std::vector<std::vector<uint8_t>> outbox_;
  bool board_armed_ = false;      // from flight_config_ack (FORCE_LANDING: still armed)
  bool board_arm_known_ = false;  // an ack since this bridge (re)connected
  int64_t last_arm_off_ns_ = -1'000'000'000'000;
  static constexpr int64_t kArmOffRepeatNs = 500'000'000;
  bool connected_ = false;
  LinkCounters counters_;
  std::atomic<bool> stop_{false};
  std::thread io_;
  bool commanding_ = false;       // a fresh command stream is being forwarded
  runtime::Time window_start_{};  // utilisation window (executor thread only)
  uint64_t window_in_ = 0, window_out_ = 0;
  double rx_Bps_ = 0, tx_Bps_ = 0;
  int64_t ctx_now_ns_ = 0, last_attitude_ns_ = -1'000'000'000;
  runtime::SampleWindow chain_latency_us_{1000};
  int64_t last_chain_stamp_ns_ = 0;
  uint32_t restarts_ = 0;        // DELTA_RESTART_COUNT from the launcher
  int64_t gap_from_ns_ = 0;      // monotonic: the previous process's exit, or our start
  double command_gap_s_ = -1.0;  // until the first command frame
  bool ticked_ = false;
  runtime::Time first_tick_{};
  std::string attitude_error_;  // last gains/TAM value that did not fit int16 x 1000
};

}  // namespace delta::spinal_bridge
