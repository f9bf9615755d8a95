#pragma once
// The spinal/* messages that cross the serial link (definitions as in jsk_aerial_robot's
// aerial_robot_nerve/spinal/msg of the jsk_aerial_robot repository). kDefinition is the
// .msg text in genmsg's normalised form (constants first), from which the md5sum is computed.
// Imu and DesireCoord exist in two firmware generations with the same type name.
#include <array>
#include <string_view>
#include <vector>

#include "delta/spinal/ros1_codec.hpp"

namespace delta::spinal {

struct FourAxisCommand {
  static constexpr std::string_view kType = "spinal/FourAxisCommand";
  static constexpr std::string_view kDefinition = "float32[3] angles\nfloat32[] base_thrust";
  std::array<float, 3> angles{};
  std::vector<float> base_thrust;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("angles", s.angles);
    v("base_thrust", s.base_thrust);
  }
};

// DELTA fork firmware: `angles` carries the gravity vector in the body frame.
struct ImuDelta {
  static constexpr std::string_view kType = "spinal/Imu";
  static constexpr std::string_view kVariant = "delta-fork";
  static constexpr std::string_view kDefinition =
      "time stamp\nfloat32[3] acc_data\nfloat32[3] gyro_data\nfloat32[3] mag_data\nfloat32[3] angles";
  Ros1Time stamp;
  std::array<float, 3> acc_data{}, gyro_data{}, mag_data{}, angles{};
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("stamp", s.stamp);
    v("acc_data", s.acc_data);
    v("gyro_data", s.gyro_data);
    v("mag_data", s.mag_data);
    v("angles", s.angles);
  }
};

// Current master firmware: quaternion [x, y, z, w].
struct ImuMaster {
  static constexpr std::string_view kType = "spinal/Imu";
  static constexpr std::string_view kVariant = "master";
  static constexpr std::string_view kDefinition =
      "time stamp\nfloat32[3] acc\nfloat32[3] gyro\nfloat32[3] mag\nfloat32[4] quaternion";
  Ros1Time stamp;
  std::array<float, 3> acc{}, gyro{}, mag{};
  std::array<float, 4> quaternion{};
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("stamp", s.stamp);
    v("acc", s.acc);
    v("gyro", s.gyro);
    v("mag", s.mag);
    v("quaternion", s.quaternion);
  }
};

struct RollPitchYawTerm {
  static constexpr std::string_view kType = "spinal/RollPitchYawTerm";
  static constexpr std::string_view kDefinition =
      "int16 roll_p\nint16 roll_i\nint16 roll_d\nint16 pitch_p\nint16 pitch_i\nint16 pitch_d\nint16 yaw_d";
  int16_t roll_p = 0, roll_i = 0, roll_d = 0, pitch_p = 0, pitch_i = 0, pitch_d = 0, yaw_d = 0;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("roll_p", s.roll_p);
    v("roll_i", s.roll_i);
    v("roll_d", s.roll_d);
    v("pitch_p", s.pitch_p);
    v("pitch_i", s.pitch_i);
    v("pitch_d", s.pitch_d);
    v("yaw_d", s.yaw_d);
  }
};

struct RollPitchYawTerms {
  static constexpr std::string_view kType = "spinal/RollPitchYawTerms";
  static constexpr std::string_view kDefinition = "spinal/RollPitchYawTerm[] motors";
  std::vector<RollPitchYawTerm> motors;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("motors", s.motors);
  }
};

struct Vector3Int16 {
  static constexpr std::string_view kType = "spinal/Vector3Int16";
  static constexpr std::string_view kDefinition = "int16 x\nint16 y\nint16 z";
  int16_t x = 0, y = 0, z = 0;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("x", s.x);
    v("y", s.y);
    v("z", s.z);
  }
};

struct TorqueAllocationMatrixInv {
  static constexpr std::string_view kType = "spinal/TorqueAllocationMatrixInv";
  static constexpr std::string_view kDefinition = "spinal/Vector3Int16[] rows";
  std::vector<Vector3Int16> rows;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("rows", s.rows);
  }
};

struct DesireCoordDelta {
  static constexpr std::string_view kType = "spinal/DesireCoord";
  static constexpr std::string_view kVariant = "delta-fork";
  static constexpr std::string_view kDefinition = "float32 roll\nfloat32 pitch\nfloat32 yaw\nuint8 coord_type";
  float roll = 0, pitch = 0, yaw = 0;
  uint8_t coord_type = 0;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("roll", s.roll);
    v("pitch", s.pitch);
    v("yaw", s.yaw);
    v("coord_type", s.coord_type);
  }
};

struct DesireCoordMaster {
  static constexpr std::string_view kType = "spinal/DesireCoord";
  static constexpr std::string_view kVariant = "master";
  static constexpr std::string_view kDefinition = "float32 roll\nfloat32 pitch\nfloat32 yaw";
  float roll = 0, pitch = 0, yaw = 0;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("roll", s.roll);
    v("pitch", s.pitch);
    v("yaw", s.yaw);
  }
};

struct MotorInfo {
  static constexpr std::string_view kType = "spinal/MotorInfo";
  static constexpr std::string_view kDefinition =
      "uint8 SQRT_MODE=0\nuint8 POLYNOMINAL_MODE=1\nfloat32 voltage\nfloat32 max_thrust\nfloat32[5] polynominal";
  static constexpr uint8_t kSqrtMode = 0, kPolynominalMode = 1;
  float voltage = 0, max_thrust = 0;
  std::array<float, 5> polynominal{};
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("voltage", s.voltage);
    v("max_thrust", s.max_thrust);
    v("polynominal", s.polynominal);
  }
};

struct PwmInfo {
  static constexpr std::string_view kType = "spinal/PwmInfo";
  static constexpr std::string_view kDefinition =
      "float32 min_pwm\nfloat32 max_pwm\nfloat32 min_thrust\nfloat32 force_landing_thrust\nuint8 pwm_conversion_mode\n"
      "spinal/MotorInfo[] motor_info";
  float min_pwm = 0, max_pwm = 0, min_thrust = 0, force_landing_thrust = 0;
  uint8_t pwm_conversion_mode = 0;
  std::vector<MotorInfo> motor_info;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("min_pwm", s.min_pwm);
    v("max_pwm", s.max_pwm);
    v("min_thrust", s.min_thrust);
    v("force_landing_thrust", s.force_landing_thrust);
    v("pwm_conversion_mode", s.pwm_conversion_mode);
    v("motor_info", s.motor_info);
  }
};

struct UavInfo {
  static constexpr std::string_view kType = "spinal/UavInfo";
  static constexpr std::string_view kDefinition =
      "uint8 DRONE=0\nuint8 HYDRUS=16\nuint8 HYDRUS_XI=17\nuint8 DRAGON=32\nuint8 motor_num\nuint8 uav_model\nuint8 "
      "baselink";
  static constexpr uint8_t kDrone = 0;
  uint8_t motor_num = 0, uav_model = 0, baselink = 0;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("motor_num", s.motor_num);
    v("uav_model", s.uav_model);
    v("baselink", s.baselink);
  }
};

struct FlightConfigCmd {
  static constexpr std::string_view kType = "spinal/FlightConfigCmd";
  static constexpr std::string_view kDefinition =
      "uint8 ARM_ON_CMD=0\nuint8 ARM_OFF_CMD=1\nuint8 FORCE_LANDING_CMD=2\nuint8 INTEGRATION_CONTROL_ON_CMD=160\n"
      "uint8 INTEGRATION_CONTROL_OFF_CMD=161\nuint8 cmd";
  static constexpr uint8_t kArmOn = 0, kArmOff = 1, kForceLanding = 2, kIntegrationOn = 160, kIntegrationOff = 161;
  uint8_t cmd = 0;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("cmd", s.cmd);
  }
};

struct ServoState {
  static constexpr std::string_view kType = "spinal/ServoState";
  static constexpr std::string_view kDefinition = "uint8 index\nint16 angle\nuint8 temp\nint16 load\nuint8 error";
  uint8_t index = 0;
  int16_t angle = 0;
  uint8_t temp = 0;
  int16_t load = 0;
  uint8_t error = 0;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("index", s.index);
    v("angle", s.angle);
    v("temp", s.temp);
    v("load", s.load);
    v("error", s.error);
  }
};

struct ServoStates {
  static constexpr std::string_view kType = "spinal/ServoStates";
  static constexpr std::string_view kDefinition = "time stamp\nspinal/ServoState[] servos";
  Ros1Time stamp;
  std::vector<ServoState> servos;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("stamp", s.stamp);
    v("servos", s.servos);
  }
};

struct ServoControlCmd {
  static constexpr std::string_view kType = "spinal/ServoControlCmd";
  static constexpr std::string_view kDefinition = "uint8[] index\nint16[] angles";
  std::vector<uint8_t> index;
  std::vector<int16_t> angles;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("index", s.index);
    v("angles", s.angles);
  }
};

struct ServoTorqueCmd {
  static constexpr std::string_view kType = "spinal/ServoTorqueCmd";
  static constexpr std::string_view kDefinition = "uint8[] index\nuint8[] torque_enable";
  std::vector<uint8_t> index, torque_enable;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("index", s.index);
    v("torque_enable", s.torque_enable);
  }
};

struct ServoTorqueStates {
  static constexpr std::string_view kType = "spinal/ServoTorqueStates";
  static constexpr std::string_view kDefinition = "uint8[] torque_enable";
  std::vector<uint8_t> torque_enable;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("torque_enable", s.torque_enable);
  }
};

struct Pwms {
  static constexpr std::string_view kType = "spinal/Pwms";
  static constexpr std::string_view kDefinition = "uint16[] motor_value";
  std::vector<uint16_t> motor_value;
  template <class S, class V>
  static void Visit(S& s, V&& v) {
    v("motor_value", s.motor_value);
  }
};

}  // namespace delta::spinal
