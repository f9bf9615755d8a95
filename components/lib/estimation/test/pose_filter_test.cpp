#include "delta/estimation/pose_filter.hpp"

#include <random>

#include <gtest/gtest.h>

namespace delta::estimation {
namespace {

// A circle of radius 0.75 m at 1 m height, yawing with the path; IMU at 200 Hz, mocap at 120 Hz
// delayed by `latency_s`. The filter is told the measurement time = receipt - assumed latency.
double RunCircle(double latency_s, double assumed_latency_s, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n_acc(0, 0.05), n_gyro(0, 0.002), n_pos(0, 0.002);
  const double r = 0.75, w = 1.0, g = 9.80665;
  auto pos = [&](double t) { return Eigen::Vector3d(r * std::cos(w * t), r * std::sin(w * t), 1.0); };
  auto rot = [&](double t) { return Eigen::Quaterniond(Eigen::AngleAxisd(w * t, Eigen::Vector3d::UnitZ())); };
  PoseFilter f;
  f.Correct(core::Time{0}, pos(0), rot(0));
  double sum = 0;
  int count = 0;
  const int64_t dt_imu = 5'000'000, dt_mocap = 8'333'333;
  int64_t next_mocap = dt_mocap;
  for (int64_t t = dt_imu; t <= 20'000'000'000; t += dt_imu) {
    const double ts = static_cast<double>(t) * 1e-9;
    const Eigen::Vector3d a_W(-r * w * w * std::cos(w * ts), -r * w * w * std::sin(w * ts), 0.0);
    const Eigen::Vector3d acc_B =
        rot(ts).conjugate() * (a_W + Eigen::Vector3d(0, 0, g)) + Eigen::Vector3d(n_acc(rng), n_acc(rng), n_acc(rng));
    const Eigen::Vector3d gyro_B = Eigen::Vector3d(0, 0, w) + Eigen::Vector3d(n_gyro(rng), n_gyro(rng), n_gyro(rng));
    f.Predict(core::Time{t}, acc_B, gyro_B);
    // Mocap samples measured at t_m arrive at t_m + latency.
    while (next_mocap + static_cast<int64_t>(latency_s * 1e9) <= t) {
      const double tm = static_cast<double>(next_mocap) * 1e-9;
      const Eigen::Vector3d pm = pos(tm) + Eigen::Vector3d(n_pos(rng), n_pos(rng), n_pos(rng));
      f.Correct(core::Time{t - static_cast<int64_t>(assumed_latency_s * 1e9)}, pm, rot(tm));
      next_mocap += dt_mocap;
    }
    if (ts > 2.0) {
      sum += (f.estimate().p_W - pos(ts)).squaredNorm();
      ++count;
    }
  }
  return std::sqrt(sum / count);
}

TEST(PoseFilterTest, LatencyCompensationBeatsUsingDelayedMocapAsCurrent) {
  const double compensated = RunCircle(0.03, 0.03, 1);
  const double naive = RunCircle(0.03, 0.0, 1);
  EXPECT_LT(compensated, 0.01) << "RMS position error with 30 ms mocap latency";
  EXPECT_LT(compensated, 0.6 * naive) << "compensated " << compensated << " m vs naive " << naive << " m";
}

TEST(PoseFilterTest, TracksAttitudeFromGyroBetweenMocapSamples) {
  PoseFilter f;
  f.Correct(core::Time{0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  for (int k = 1; k <= 200; ++k)
    f.Predict(core::Time{k * 5'000'000}, Eigen::Vector3d(0, 0, 9.80665), Eigen::Vector3d(0.5, 0, 0));
  const Eigen::AngleAxisd aa(f.estimate().q_WB);
  EXPECT_NEAR(aa.angle(), 0.5, 1e-9) << "0.5 rad/s for 1 s";
}

// A bridge restart: the IMU stops for 1 s while the robot drops 0.4 m onto the floor (mocap
// keeps coming), then the IMU returns with the robot at rest. The bias must not absorb the fall,
// and the velocity must read rest soon after, not swing for seconds.
TEST(PoseFilterTest, AnImuGapIsBridgedByMocapWithoutCorruptingTheBias) {
  const double g = 9.80665;
  PoseFilter f;
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  auto z_at = [&](double t) { return t < 1.0 ? 0.8 : (t < 1.4 ? 0.8 - 0.4 * (t - 1.0) / 0.4 : 0.4); };
  f.Correct(core::Time{0}, Eigen::Vector3d(0, 0, z_at(0)), level);
  const int64_t dt_imu = 5'000'000, dt_mocap = 8'333'333;
  int64_t next_mocap = dt_mocap;
  double max_v_after = 0;
  for (int64_t t = dt_imu; t <= 4'000'000'000; t += dt_imu) {
    const double ts = static_cast<double>(t) * 1e-9;
    const bool imu = ts < 0.9 || ts > 1.9;
    if (imu) f.Predict(core::Time{t}, Eigen::Vector3d(0, 0, g), Eigen::Vector3d::Zero());
    while (next_mocap <= t) {
      f.Correct(core::Time{next_mocap}, Eigen::Vector3d(0, 0, z_at(static_cast<double>(next_mocap) * 1e-9)), level);
      next_mocap += dt_mocap;
    }
    if (ts > 2.2) max_v_after = std::max(max_v_after, f.estimate().v_W.norm());
  }
  EXPECT_LT(f.estimate().acc_bias_B.norm(), 0.05) << f.estimate().acc_bias_B.transpose();
  EXPECT_LT(max_v_after, 0.05);
  EXPECT_NEAR(f.estimate().p_W.z(), 0.4, 0.01);
}

// The estimator's own process hung for 1 s while the robot dropped 0.8 m (neither IMU nor mocap
// processed): when it resumes, the first IMU sample comes before the first mocap one; the state
// must jump to the measurement, not be pulled towards it with the observer's gains.
TEST(PoseFilterTest, AfterItsOwnHangTheFilterResyncsToMocapInsteadOfSwinging) {
  const double g = 9.80665;
  PoseFilter f;
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  f.Correct(core::Time{0}, Eigen::Vector3d(0, 0, 0.8), level);
  const int64_t dt_imu = 5'000'000, dt_mocap = 8'333'333;
  int64_t next_mocap = dt_mocap;
  double max_v_after = 0;
  for (int64_t t = dt_imu; t <= 4'000'000'000; t += dt_imu) {
    const double ts = static_cast<double>(t) * 1e-9;
    const bool hung = ts > 1.0 && ts < 2.0;
    const double z = ts <= 1.0 ? 0.8 : 0.0;  // it fell while hung
    if (hung) continue;
    if (ts >= 2.0 && next_mocap < t - dt_mocap) next_mocap = t - dt_mocap;  // the backlog is dropped (keep-last)
    f.Predict(core::Time{t}, Eigen::Vector3d(0, 0, g), Eigen::Vector3d::Zero());
    while (next_mocap <= t) {
      f.Correct(core::Time{next_mocap}, Eigen::Vector3d(0, 0, z), level);
      next_mocap += dt_mocap;
    }
    if (ts > 2.1) max_v_after = std::max(max_v_after, f.estimate().v_W.norm());
  }
  EXPECT_LT(max_v_after, 0.05);
  EXPECT_LT(f.estimate().acc_bias_B.norm(), 0.05) << f.estimate().acc_bias_B.transpose();
  EXPECT_NEAR(f.estimate().p_W.z(), 0.0, 0.01);
}

TEST(PoseFilterTest, SamplesItCannotUseAreCounted) {
  PoseFilter f;
  f.Correct(core::Time{0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  const Eigen::Vector3d g(0, 0, 9.80665), w = Eigen::Vector3d::Zero();
  f.Predict(core::Time{5'000'000}, g, w);
  f.Predict(core::Time{10'000'000}, g, w);
  EXPECT_EQ(f.anomalies().imu_not_after_previous, 0u);
  f.Predict(core::Time{10'000'000}, g, w);
  f.Predict(core::Time{8'000'000}, g, w);
  EXPECT_EQ(f.anomalies().imu_not_after_previous, 2u) << "a repeated and an older stamp";
  f.Predict(core::Time{400'000'000}, g, w);
  EXPECT_EQ(f.anomalies().imu_gaps, 1u);
}

}  // namespace
}  // namespace delta::estimation
