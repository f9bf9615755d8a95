#pragma once
// Raw servo counts <-> radians as the original servo_bridge converts them:
//   rad = scale * sign * (raw - zero).
#include <cmath>
#include <cstdint>

namespace delta::spinal {

struct ServoCodec {
  double scale_rad_per_count = 0.00076699;
  int zero = 2047;
  int sign = 1;
  double ToRad(int raw) const { return scale_rad_per_count * sign * (raw - zero); }
  int16_t ToRaw(double rad) const {
    return static_cast<int16_t>(std::lround(rad / (scale_rad_per_count * sign)) + zero);
  }
};

// The DELTA servo table: joints (ids 1, 3) and gimbals (ids 0, 2, 4), config/20240722/Servo.yaml.
inline ServoCodec JointServoCodec() { return {0.00076699, 2047, 1}; }
inline ServoCodec GimbalServoCodec() { return {0.00230209525, 2047, -1}; }

}  // namespace delta::spinal
