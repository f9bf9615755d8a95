#pragma once
// Sensor realism for the twin, all from one seeded generator: IMU noise and constant biases,
// motion capture at a fixed rate with noise and latency, battery sag under load.
#include <deque>
#include <random>

#include <Eigen/Geometry>

namespace delta::sim {

struct ImuNoise {
  double acc_std_mps2 = 0.05, gyro_std_radps = 0.002, acc_bias_std = 0.05, gyro_bias_std = 0.002;
};

class ImuModel {
 public:
  ImuModel(std::mt19937& rng, ImuNoise n) : rng_(rng), n_(n) {
    std::normal_distribution<double> ab(0, n.acc_bias_std), gb(0, n.gyro_bias_std);
    acc_bias_ = Eigen::Vector3d(ab(rng), ab(rng), ab(rng));
    gyro_bias_ = Eigen::Vector3d(gb(rng), gb(rng), gb(rng));
  }
  Eigen::Vector3d Acc(const Eigen::Vector3d& truth) { return truth + acc_bias_ + Noise(n_.acc_std_mps2); }
  Eigen::Vector3d Gyro(const Eigen::Vector3d& truth) { return truth + gyro_bias_ + Noise(n_.gyro_std_radps); }

 private:
  Eigen::Vector3d Noise(double s) {
    std::normal_distribution<double> d(0, s);
    return Eigen::Vector3d(d(rng_), d(rng_), d(rng_));
  }
  std::mt19937& rng_;
  ImuNoise n_;
  Eigen::Vector3d acc_bias_, gyro_bias_;
};

struct MocapSample {
  double t_s = 0;  // measurement time
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};

// Samples at `rate_hz`, releases each after `latency_s` (as a motion-capture system would).
class MocapModel {
 public:
  MocapModel(std::mt19937& rng, double rate_hz, double latency_s, double pos_std_m, double att_std_rad)
      : rng_(rng), period_(1.0 / rate_hz), latency_(latency_s), pos_std_(pos_std_m), att_std_(att_std_rad) {}
  // Call every physics step; returns true and fills `out` when a sample is due for release.
  bool Update(double t, const Eigen::Vector3d& p, const Eigen::Quaterniond& q, MocapSample& out) {
    if (t + 1e-12 >= next_) {
      std::normal_distribution<double> dp(0, pos_std_), da(0, att_std_);
      const Eigen::Quaterniond dq(Eigen::AngleAxisd(da(rng_), Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(da(rng_), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(da(rng_), Eigen::Vector3d::UnitZ()));
      queue_.push_back({t, p + Eigen::Vector3d(dp(rng_), dp(rng_), dp(rng_)), (q * dq).normalized()});
      next_ += period_;
    }
    if (!queue_.empty() && t + 1e-12 >= queue_.front().t_s + latency_) {
      out = queue_.front();
      queue_.pop_front();
      return true;
    }
    return false;
  }

 private:
  std::mt19937& rng_;
  double period_, latency_, pos_std_, att_std_;
  double next_ = 0.0;
  std::deque<MocapSample> queue_;
};

// Battery voltage sags with the current the motors draw (internal resistance of a 6S pack).
// A 6S pack with ~30 mOhm internal resistance (assumed; the original Battery.yaml 0.33 Ohm would
// drop 16 V at the 50 A hover current).
inline double BatteryVoltage(double power_W, double open_circuit_V = 25.2, double resistance_ohm = 0.03) {
  const double current = power_W / open_circuit_V;
  return open_circuit_V - resistance_ohm * current;
}

}  // namespace delta::sim
