#include "delta/estimation/pose_filter.hpp"

#include <algorithm>

namespace delta::estimation {

namespace {
constexpr int64_t kHistoryNs = 500'000'000;
// IMU silent this long (40 samples at 200 Hz): the strapdown has nothing to integrate. The
// filter then follows the mocap (velocity from its differences, bias left alone) and restarts
// the integration at the next IMU sample instead of integrating the whole gap in one step. Both
// had corrupted the estimate after a bridge restart: the bias absorbed the fall the IMU did not
// see, the velocity swung +0.34 / -0.15 m/s for 5 s on a robot resting on the floor.
constexpr int64_t kImuGapNs = 200'000'000;
constexpr double kGapVelocityBlend = 0.2;  // per mocap sample: 1 mm noise -> ~0.05 m/s
}  // namespace

void PoseFilter::Apply(int64_t dt_ns, const Eigen::Vector3d& acc, const Eigen::Vector3d& gyro, PoseEstimate& x) const {
  const double dt = static_cast<double>(dt_ns) * 1e-9;
  if (dt <= 0) return;
  const Eigen::Vector3d a_W = x.q_WB * (acc - x.acc_bias_B) - Eigen::Vector3d(0, 0, g_.gravity);
  x.p_W += x.v_W * dt + 0.5 * a_W * dt * dt;
  x.v_W += a_W * dt;
  const double angle = gyro.norm() * dt;
  if (angle > 0) x.q_WB = (x.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(angle, gyro.normalized()))).normalized();
  x.w_B = gyro;
}

void PoseFilter::Predict(core::Time t, const Eigen::Vector3d& acc, const Eigen::Vector3d& gyro) {
  const int64_t t_ns = t.ns;
  if (!initialised_) return;
  if (t_ns - t_ns_ > kImuGapNs) {
    ++anomalies_.imu_gaps;
    history_.clear();
    t_ns_ = t_ns;
    x_.w_B = gyro;
    // The state is as old as the gap (the estimator itself may have been hung): take the next
    // mocap sample as it is instead of correcting towards it with the observer's gains (a 0.8 m
    // innovation made 1.2 m/s on a robot resting on the floor).
    resync_ = true;
    return;
  }
  if (t_ns <= t_ns_) ++anomalies_.imu_not_after_previous;
  history_.push_back({t_ns, acc, gyro, x_});
  Apply(t_ns - t_ns_, acc, gyro, x_);
  t_ns_ = std::max(t_ns_, t_ns);
  while (!history_.empty() && history_.front().t_ns < t_ns_ - kHistoryNs) history_.pop_front();
}

void PoseFilter::Correct(core::Time t, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  const int64_t t_ns = t.ns;
  if (!initialised_) {
    x_.p_W = p;
    x_.q_WB = q.normalized();
    x_.v_W.setZero();
    t_ns_ = t_ns;
    last_correction_ns_ = t_ns;
    last_mocap_p_ = p;
    initialised_ = true;
    return;
  }
  const double since_mocap = static_cast<double>(t_ns - last_correction_ns_) * 1e-9;
  const Eigen::Vector3d mocap_velocity = since_mocap > 0 && since_mocap < 0.1
                                             ? Eigen::Vector3d((p - last_mocap_p_) / since_mocap)
                                             : Eigen::Vector3d::Zero();
  last_mocap_p_ = p;
  if (resync_) {
    resync_ = false;
    x_.p_W = p;
    x_.q_WB = q.normalized();
    x_.v_W = mocap_velocity;
    innovation_p_.setZero();
    innovation_att_ = 0.0;
    last_correction_ns_ = t_ns;
    history_.clear();
    return;
  }
  if (t_ns - t_ns_ > kImuGapNs) {
    if (since_mocap > 0 && since_mocap < 0.1) x_.v_W += kGapVelocityBlend * (mocap_velocity - x_.v_W);
    x_.p_W = p;
    x_.q_WB = q.normalized();
    innovation_p_.setZero();
    innovation_att_ = 0.0;
    last_correction_ns_ = t_ns;
    history_.clear();
    return;
  }
  // Rewind to the last IMU sample at or before the measurement.
  size_t k = history_.size();
  while (k > 0 && history_[k - 1].t_ns > t_ns) --k;
  PoseEstimate x = k < history_.size() ? history_[k].before : x_;
  const int64_t t_x = k == 0 ? t_ns : (k < history_.size() ? history_[k - 1].t_ns : t_ns_);
  // Correct at the measurement time.
  innovation_p_ = p - x.p_W;
  const double since = std::clamp(static_cast<double>(t_ns - last_correction_ns_) * 1e-9, 0.0, 0.1);
  last_correction_ns_ = t_ns;
  x.p_W += g_.position * innovation_p_;
  x.v_W += g_.velocity * since * innovation_p_;
  // A reading too high makes the prediction run ahead of the measurement: the bias grows.
  x.acc_bias_B -= g_.accel_bias * since * (x.q_WB.conjugate() * innovation_p_);
  const Eigen::Quaterniond dq = x.q_WB.conjugate() * q.normalized();
  const Eigen::AngleAxisd aa(dq);
  innovation_att_ = std::abs(aa.angle());
  x.q_WB = (x.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(g_.attitude * aa.angle(), aa.axis()))).normalized();
  // Replay the IMU samples after it.
  int64_t t_prev = t_x;
  for (size_t i = k; i < history_.size(); ++i) {
    history_[i].before = x;
    Apply(history_[i].t_ns - t_prev, history_[i].acc, history_[i].gyro, x);
    t_prev = history_[i].t_ns;
  }
  x_ = x;
}

}  // namespace delta::estimation
