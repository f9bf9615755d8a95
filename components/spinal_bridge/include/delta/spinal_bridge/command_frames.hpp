#pragma once
// The supervisor's board command as Spinal frames: the arm sequence (uav_info, motor_info, ARM_ON
// until acknowledged), ARM_OFF as a level, rotor thrusts, servo targets and, at 50 Hz, the board
// attitude loop's gains and allocation inverse.
#include <array>
#include <cstdint>
#include <string>

#include "delta/msg/messages.hpp"
#include "delta/spinal_bridge/spinal_link.hpp"

namespace delta::spinal_bridge {

// What the firmware needs before it arms (motor_info, PWM limits, force-landing floor).
struct MotorSetup {
  double max_thrust_N = 26.5;
  double min_pwm = 0.55, max_pwm = 0.9;
  double force_landing_thrust_N = 5.0;
  double reference_voltage_V = 25.2;
  std::array<double, 5> polynomial{};  // pwm[%] = sum p_k (thrust/10)^k
};

class CommandFrames {
 public:
  CommandFrames(SpinalLink& link, MotorSetup motor) : link_(link), motor_(motor) {}
  // Queues the frames for command `c` at `now_ns`, given the board's acknowledged arm state.
  void Send(const msg::ActuatorCommand& c, int64_t now_ns, const BoardArmState& board);
  void SendForceLanding();
  // The last gains/allocation-inverse value that did not fit the board's int16 x 1000 ("" if none).
  const std::string& attitude_error() const { return attitude_error_; }

 private:
  void SendArmSequence(const msg::ActuatorCommand& c);
  void SendActuators(const msg::ActuatorCommand& c);
  void SendAttitudeLoop(const msg::ActuatorCommand& c);

  SpinalLink& link_;
  const MotorSetup motor_;
  static constexpr int64_t kArmOffRepeatNs = 500'000'000;
  static constexpr int64_t kAttitudePeriodNs = 20'000'000;
  int64_t last_arm_off_ns_ = -1'000'000'000'000;
  int64_t last_attitude_ns_ = -1'000'000'000;
  std::string attitude_error_;
};

}  // namespace delta::spinal_bridge
