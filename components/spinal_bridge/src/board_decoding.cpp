#include "delta/spinal_bridge/board_decoding.hpp"

#include "delta/spinal/servo_codec.hpp"
#include "delta/spinal/spinal_msgs.hpp"

namespace delta::spinal_bridge {

using namespace delta::spinal;

msg::ImuSample DecodeImu(const std::string& variant, std::span<const uint8_t> payload) {
  msg::ImuSample s{};
  if (variant == "delta-fork") {
    const auto m = Deserialize<ImuDelta>(payload);
    for (size_t k = 0; k < 3; ++k) {
      s.acc_mps2[k] = m.acc_data[k];
      s.gyro_radps[k] = m.gyro_data[k];
      s.mag_uT[k] = m.mag_data[k];
      s.gravity_body[k] = m.angles[k];
    }
    s.gravity_valid = true;
  } else {
    const auto m = Deserialize<ImuMaster>(payload);
    for (size_t k = 0; k < 3; ++k) {
      s.acc_mps2[k] = m.acc[k];
      s.gyro_radps[k] = m.gyro[k];
      s.mag_uT[k] = m.mag[k];
    }
    s.gravity_valid = false;  // master firmware sends a quaternion instead
  }
  s.acc_valid = s.gyro_valid = s.mag_valid = true;
  return s;
}

msg::ServoStates DecodeServoStates(std::span<const uint8_t> payload) {
  const auto m = Deserialize<spinal::ServoStates>(payload);
  msg::ServoStates s{};
  for (const auto& sv : m.servos) {
    if (s.count == msg::kMaxServos) break;
    auto& o = s.servos[s.count++];
    const bool joint = sv.index % 2 == 1;
    o.index = sv.index;
    o.kind = joint ? delta_msg_SERVO_JOINT : delta_msg_SERVO_GIMBAL;
    o.link = static_cast<uint8_t>(sv.index / 2);
    o.angle_rad = (joint ? JointServoCodec() : GimbalServoCodec()).ToRad(sv.angle);
    o.velocity_valid = false;
    o.load_frac = sv.load * 1e-3;  // the servo reports load in 0.1 % of stall
    o.temperature_C = sv.temp;
    o.error_code = sv.error;
  }
  return s;
}

}  // namespace delta::spinal_bridge
