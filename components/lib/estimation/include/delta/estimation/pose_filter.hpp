#pragma once
// Baselink pose filter: IMU strapdown prediction (gyro -> attitude, specific force -> velocity ->
// position) corrected by delayed motion-capture poses. The correction is applied at the
// measurement's time: the filter keeps a short history of states and IMU samples, rewinds to the
// measurement, corrects with fixed gains (a steady-state observer: position, velocity and the
// accelerometer's bias) and replays the IMU samples since. Without IMU for 0.2 s it follows the
// mocap alone (bias kept) and restarts the integration when the IMU returns. Pure: time is an
// argument.
#include <cstdint>
#include <deque>

#include <Eigen/Geometry>

#include "delta/core/time.hpp"

namespace delta::estimation {

struct PoseFilterGains {
  double position = 0.25;  // fraction of the position innovation applied per mocap sample
  double velocity = 20.0;  // 1/s^2 per metre of innovation, times the time since the last sample
  // 1/s^3 per metre of innovation, times the time since the last sample: the accelerometer bias.
  // Without it a constant bias b leaves the velocity off by b x position / velocity gain (0.1 m/s
  // for the twin's 0.07 m/s^2: the robot seemed to climb while resting on the floor).
  double accel_bias = 20.0;
  double attitude = 0.1;  // fraction of the attitude innovation per sample
  double gravity = 9.80665;
};

struct PoseEstimate {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero(), v_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_bias_B = Eigen::Vector3d::Zero();  // estimated accelerometer bias
};

// Samples the filter could not use as they came, counted (the estimator reports them).
struct FilterAnomalies {
  uint64_t imu_not_after_previous = 0;  // stamped at or before the previous IMU sample: not integrated
  uint64_t imu_gaps = 0;                // more than 200 ms after the previous: integration restarted
};

class PoseFilter {
 public:
  explicit PoseFilter(PoseFilterGains g = {}) : g_(g) {}
  // IMU sample taken at `t`: specific force and angular rate in the baselink frame.
  void Predict(core::Time t, const Eigen::Vector3d& acc_B, const Eigen::Vector3d& gyro_B);
  // Mocap pose measured at `t` (may be older than the last IMU sample). The first one initialises.
  void Correct(core::Time t, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_WB);
  bool initialised() const { return initialised_; }
  const PoseEstimate& estimate() const { return x_; }
  const Eigen::Vector3d& last_position_innovation() const { return innovation_p_; }
  double last_attitude_innovation() const { return innovation_att_; }
  const FilterAnomalies& anomalies() const { return anomalies_; }

 private:
  struct Sample {
    int64_t t_ns;
    Eigen::Vector3d acc, gyro;
    PoseEstimate before;  // state before this sample was applied
  };
  void Apply(int64_t dt_ns, const Eigen::Vector3d& acc, const Eigen::Vector3d& gyro, PoseEstimate& x) const;
  PoseFilterGains g_;
  PoseEstimate x_;
  int64_t t_ns_ = 0;
  int64_t last_correction_ns_ = 0;
  bool initialised_ = false;
  bool resync_ = false;  // the IMU returned after a gap: the next mocap sample resets the state
  Eigen::Vector3d last_mocap_p_ = Eigen::Vector3d::Zero();
  std::deque<Sample> history_;  // IMU samples of the last 0.5 s
  Eigen::Vector3d innovation_p_ = Eigen::Vector3d::Zero();
  double innovation_att_ = 0.0;
  FilterAnomalies anomalies_;
};

}  // namespace delta::estimation
