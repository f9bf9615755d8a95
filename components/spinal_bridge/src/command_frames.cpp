#include "delta/spinal_bridge/command_frames.hpp"

#include "delta/spinal/fixed_point.hpp"
#include "delta/spinal/ros_msgs.hpp"
#include "delta/spinal/servo_codec.hpp"
#include "delta/spinal/spinal_msgs.hpp"

namespace delta::spinal_bridge {

using namespace delta::spinal;

void CommandFrames::Send(const msg::ActuatorCommand& c, int64_t now_ns, const BoardArmState& board) {
  if (c.armed && !board.armed) {
    SendArmSequence(c);
  } else if (!c.armed && (board.armed || !board.known) && now_ns - last_arm_off_ns_ >= kArmOffRepeatNs) {
    // Disarmed is a level, not an edge: while the supervisor says disarmed and the board has not
    // acknowledged ARM_OFF (after a start or a restart of this bridge, or armed), ARM_OFF is sent
    // again at 2 Hz; a disarmed Spinal just acknowledges it.
    last_arm_off_ns_ = now_ns;
    link_.Send("flight_config_cmd", FlightConfigCmd{FlightConfigCmd::kArmOff});
  }
  SendActuators(c);
  // Board attitude loop: gains and the allocation inverse at 50 Hz, as the original controller.
  if (now_ns - last_attitude_ns_ >= kAttitudePeriodNs) {
    last_attitude_ns_ = now_ns;
    SendAttitudeLoop(c);
  }
}

void CommandFrames::SendForceLanding() {
  link_.Send("flight_config_cmd", FlightConfigCmd{FlightConfigCmd::kForceLanding});
}

void CommandFrames::SendArmSequence(const msg::ActuatorCommand& c) {
  // The firmware arms only after uav_info and motor_info; ARM_ON is repeated until acknowledged.
  const auto uav = UavInfo{c.rotor_count, UavInfo::kDrone, 2};
  PwmInfo pwm{static_cast<float>(motor_.min_pwm),
              static_cast<float>(motor_.max_pwm),
              0.0f,
              static_cast<float>(motor_.force_landing_thrust_N),
              MotorInfo::kPolynominalMode,
              {}};
  MotorInfo mi{static_cast<float>(motor_.reference_voltage_V), static_cast<float>(motor_.max_thrust_N), {}};
  for (size_t k = 0; k < 5; ++k) mi.polynominal[k] = static_cast<float>(motor_.polynomial[k]);
  pwm.motor_info.push_back(mi);
  link_.Send("uav_info", uav);
  link_.Send("motor_info", pwm);
  link_.Send("flight_config_cmd", FlightConfigCmd{FlightConfigCmd::kArmOn});
}

void CommandFrames::SendActuators(const msg::ActuatorCommand& c) {
  FourAxisCommand f;
  for (int i = 0; i < c.rotor_count; ++i) f.base_thrust.push_back(c.armed ? static_cast<float>(c.thrust_N[i]) : 0.0f);
  link_.Send("four_axes/command", f);
  ServoControlCmd s;
  for (int i = 0; i < c.rotor_count; ++i) {
    s.index.push_back(static_cast<uint8_t>(2 * i));
    s.angles.push_back(GimbalServoCodec().ToRaw(c.vectoring_rad[i]));
  }
  if (c.joint_targets_valid) {
    for (int j = 0; j < c.joint_count; ++j) {
      s.index.push_back(static_cast<uint8_t>(2 * j + 1));
      s.angles.push_back(JointServoCodec().ToRaw(c.joint_target_rad[j]));
    }
  }
  link_.Send("servo/target_states", s);
}

void CommandFrames::SendAttitudeLoop(const msg::ActuatorCommand& c) {
  std::string error;
  RollPitchYawTerm g;
  int16_t* fields[7] = {&g.roll_p, &g.roll_i, &g.roll_d, &g.pitch_p, &g.pitch_i, &g.pitch_d, &g.yaw_d};
  bool ok = true;
  for (int k = 0; k < 7 && ok; ++k) {
    const auto v = ToMilli(c.board_gains[k], "board_gains[" + std::to_string(k) + "]", &error);
    ok = v.has_value();
    if (ok) *fields[k] = *v;
  }
  if (ok) link_.Send("rpy/gain", RollPitchYawTerms{{g}});
  if (ok && c.torque_allocation_inv_valid) {
    TorqueAllocationMatrixInv tam;
    for (int i = 0; i < c.rotor_count && ok; ++i) {
      Vector3Int16 row;
      int16_t* axes[3] = {&row.x, &row.y, &row.z};
      for (int k = 0; k < 3 && ok; ++k) {
        const auto v = ToMilli(c.torque_allocation_inv[3 * i + k],
                               "torque_allocation_inv[" + std::to_string(i) + "][" + std::to_string(k) + "]", &error);
        ok = v.has_value();
        if (ok) *axes[k] = *v;
      }
      tam.rows.push_back(row);
    }
    if (ok) link_.Send("torque_allocation_matrix_inv", tam);
  }
  if (ok) link_.Send("desire_coordinate", DesireCoordDelta{});
  // Not sent, and reported: the board keeps its previous values.
  attitude_error_ = ok ? std::string() : error;
}

}  // namespace delta::spinal_bridge
