#include "emulated_spinal/spinal_emulator.hpp"

#include <algorithm>

namespace delta::sim {

using namespace delta::spinal;

namespace {
constexpr int64_t kCommandTimeoutNs = 500'000'000;  // firmware failsafe
constexpr double kForceLandingStepN = 0.0025;       // per 1 ms tick

void Append(std::vector<uint8_t>& out, const std::vector<uint8_t>& f) { out.insert(out.end(), f.begin(), f.end()); }
}  // namespace

SpinalEmulator::SpinalEmulator(int motors) : motors_(motors) {
  out_.thrust_N.assign(static_cast<size_t>(motors), 0.0);
  // Registration order as on the DELTA fork: publishers first get 150.., subscribers 100...
  imu_id_ = link_.AddPublisher<ImuDelta>("imu");
  servo_id_ = link_.AddPublisher<ServoStates>("servo/states");
  battery_id_ = link_.AddPublisher<Float32>("battery_voltage_status");
  ack_id_ = link_.AddPublisher<UInt8>("flight_config_ack");
  link_.AddSubscriber<FourAxisCommand>("four_axes/command", [this](std::span<const uint8_t> p) {
    const auto c = Deserialize<FourAxisCommand>(p);
    last_command_ns_ = now_ns_;
    if (out_.armed && !out_.force_landing) {
      for (size_t i = 0; i < out_.thrust_N.size() && i < c.base_thrust.size(); ++i) out_.thrust_N[i] = c.base_thrust[i];
    }
  });
  link_.AddSubscriber<FlightConfigCmd>("flight_config_cmd", [this](std::span<const uint8_t> p) { OnFlightConfig(Deserialize<FlightConfigCmd>(p), now_ns_); });
  link_.AddSubscriber<UavInfo>("uav_info", [this](std::span<const uint8_t> p) {
    have_uav_info_ = Deserialize<UavInfo>(p).motor_num > 0;
  });
  link_.AddSubscriber<PwmInfo>("motor_info", [this](std::span<const uint8_t> p) {
    pwm_info_ = Deserialize<PwmInfo>(p);
    have_motor_info_ = pwm_info_.max_pwm > pwm_info_.min_pwm;
  });
  link_.AddSubscriber<ServoControlCmd>("servo/target_states", [this](std::span<const uint8_t> p) {
    const auto c = Deserialize<ServoControlCmd>(p);
    for (size_t i = 0; i < c.index.size() && i < c.angles.size(); ++i) {
      const int id = c.index[i];
      if (id == 1 || id == 3) {
        auto& t = out_.joint_target_rad;
        t.resize(2);
        t[static_cast<size_t>(id / 2)] = spinal::JointServoCodec().ToRad(c.angles[i]);
      } else if (id == 0 || id == 2 || id == 4) {
        auto& t = out_.gimbal_target_rad;
        t.resize(3);
        t[static_cast<size_t>(id / 2)] = spinal::GimbalServoCodec().ToRad(c.angles[i]);
      }
    }
  });
  link_.AddSubscriber<DesireCoordDelta>("desire_coordinate", [](std::span<const uint8_t> p) { (void)Deserialize<DesireCoordDelta>(p); });
  link_.AddSubscriber<RollPitchYawTerms>("rpy/gain", [](std::span<const uint8_t> p) { (void)Deserialize<RollPitchYawTerms>(p); });
  link_.AddSubscriber<TorqueAllocationMatrixInv>("torque_allocation_matrix_inv",
                                                 [](std::span<const uint8_t> p) { (void)Deserialize<TorqueAllocationMatrixInv>(p); });
}

void SpinalEmulator::OnFlightConfig(const FlightConfigCmd& c, int64_t) {
  switch (c.cmd) {
    case FlightConfigCmd::kArmOn:
      // The firmware arms only once it knows the motors (uav_info) and their PWM mapping.
      if (!have_uav_info_ || !have_motor_info_) return;
      out_.armed = true;
      out_.force_landing = false;
      break;
    case FlightConfigCmd::kArmOff:
      out_.armed = false;
      out_.force_landing = false;
      std::fill(out_.thrust_N.begin(), out_.thrust_N.end(), 0.0);
      last_command_ns_ = -1;
      break;
    case FlightConfigCmd::kForceLanding:
      if (out_.armed) out_.force_landing = true;
      break;
    default:
      break;
  }
  Append(pending_, link_.Publish(ack_id_, UInt8{c.cmd}));
}

std::vector<uint8_t> SpinalEmulator::OnBytes(std::span<const uint8_t> bytes, int64_t now_ns) {
  now_ns_ = now_ns;
  try {
    return link_.OnBytes(bytes, now_ns);
  } catch (const DecodeError&) {
    return {};  // the firmware would misread such a payload; the emulator drops it
  }
}

std::vector<uint8_t> SpinalEmulator::Step(int64_t now_ns, const BoardSensors& s) {
  now_ns_ = now_ns;
  ++tick_;
  std::vector<uint8_t> out;
  out.swap(pending_);
  Append(out, link_.Spin(now_ns));
  // Failsafe: commands stopped while armed -> force landing, announced like the firmware does.
  if (out_.armed && !out_.force_landing && last_command_ns_ >= 0 && now_ns - last_command_ns_ > kCommandTimeoutNs) {
    out_.force_landing = true;
    Append(out, link_.Publish(ack_id_, UInt8{FlightConfigCmd::kForceLanding}));
  }
  if (out_.force_landing) {
    const double floor = pwm_info_.force_landing_thrust;
    for (auto& t : out_.thrust_N) t = std::max(floor, t - kForceLandingStepN);
  }
  if (tick_ % 5 == 0) {
    ImuDelta imu;
    imu.stamp = link_.Now(now_ns);
    for (int k = 0; k < 3; ++k) {
      imu.acc_data[static_cast<size_t>(k)] = static_cast<float>(s.acc_mps2[k]);
      imu.gyro_data[static_cast<size_t>(k)] = static_cast<float>(s.gyro_radps[k]);
      imu.mag_data[static_cast<size_t>(k)] = static_cast<float>(s.mag_uT[k]);
    }
    const Eigen::Vector3d g = s.acc_mps2.normalized();  // the AHRS's gravity estimate at rest
    for (int k = 0; k < 3; ++k) imu.angles[static_cast<size_t>(k)] = static_cast<float>(g[k]);
    Append(out, link_.Publish(imu_id_, imu));
  }
  if (tick_ % 20 == 0) {
    ServoStates st;
    st.stamp = link_.Now(now_ns);
    for (size_t g = 0; g < s.gimbal_rad.size(); ++g) st.servos.push_back({static_cast<uint8_t>(2 * g), spinal::GimbalServoCodec().ToRaw(s.gimbal_rad[g]), 35, 0, 0});
    for (size_t j = 0; j < s.joint_rad.size(); ++j) st.servos.push_back({static_cast<uint8_t>(2 * j + 1), spinal::JointServoCodec().ToRaw(s.joint_rad[j]), 35, 0, 0});
    Append(out, link_.Publish(servo_id_, st));
  }
  if (tick_ % 100 == 0) Append(out, link_.Publish(battery_id_, Float32{static_cast<float>(s.battery_V)}));
  return out;
}

}  // namespace delta::sim
