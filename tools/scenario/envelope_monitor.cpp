#include "scenario/envelope_monitor.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "delta/model/kinematics.hpp"

namespace delta::tools {

namespace {

bool Flying(delta_msg_FlightState s) {
  return s == delta_msg_FS_TAKEOFF || s == delta_msg_FS_HOVER || s == delta_msg_FS_LAND || s == delta_msg_FS_STOP;
}

constexpr double kTakeoffWindowInHoverS = 3.0;
constexpr double kReachedM = 0.05;

}  // namespace

EnvelopeMonitor::EnvelopeMonitor(const model::RobotDescription& d, double takeoff_height_m)
    : desc_(d), kin_(std::make_unique<model::Kinematics>(d)), takeoff_height_m_(takeoff_height_m) {}

void EnvelopeMonitor::OnMode(double t, const msg::ModeState& m) {
  const auto s = m.flight_state;
  if (s == state_) return;
  if (s == delta_msg_FS_TAKEOFF && have_state_) {
    ++stats_.takeoffs;
    takeoff_t0_ = t;
    takeoff_target_z_ = last_state_.p_WC_m[2] + takeoff_height_m_;
    takeoff_reached_ = false;
    hover_t0_ = NAN;
  }
  if (s == delta_msg_FS_HOVER && state_ == delta_msg_FS_TAKEOFF) hover_t0_ = t;
  if (s == delta_msg_FS_LAND) land_t0_ = t;
  if (s == delta_msg_FS_STOP && !std::isnan(land_t0_)) {
    ++stats_.landings;
    Max(stats_.landing_time_s, t - land_t0_);
    stop_t0_ = t;
  }
  if (s == delta_msg_FS_ARM_OFF && state_ == delta_msg_FS_STOP) Max(stats_.touchdown_to_disarm_s, t - stop_t0_);
  if (s != delta_msg_FS_TAKEOFF && s != delta_msg_FS_HOVER) takeoff_target_z_ = NAN;
  state_ = s;
  state_since_s_ = t;
}

void EnvelopeMonitor::OnState(double t, const msg::RobotState& s) {
  if (!s.valid) return;
  last_state_ = s;
  have_state_ = true;
  if (std::isnan(takeoff_target_z_)) return;
  if (!std::isnan(hover_t0_) && t - hover_t0_ > kTakeoffWindowInHoverS) {
    takeoff_target_z_ = NAN;
    return;
  }
  const double above = s.p_WC_m[2] - takeoff_target_z_;
  Max(stats_.takeoff_overshoot_m, std::max(0.0, above));
  if (!takeoff_reached_ && std::abs(above) < kReachedM) {
    takeoff_reached_ = true;
    Max(stats_.takeoff_time_s, t - takeoff_t0_);
  }
}

void EnvelopeMonitor::OnBoardCommand(const msg::ActuatorCommand& c) {
  const bool flight = c.armed && c.allocator == delta_msg_ALLOC_FLIGHT && Flying(state_);
  if (flight && have_cmd_ && last_cmd_.armed && last_cmd_.allocator == delta_msg_ALLOC_FLIGHT) {
    for (int i = 0; i < c.rotor_count; ++i)
      stats_.max_vectoring_step_rad =
          std::max(stats_.max_vectoring_step_rad, std::abs(c.vectoring_rad[i] - last_cmd_.vectoring_rad[i]));
  }
  const int n = desc_.link_count();
  if (flight && have_state_ && last_state_.joint_count == desc_.joint_count() && c.rotor_count == n) {
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(last_state_.joint_angle_rad, desc_.joint_count());
    const Eigen::VectorXd phi = Eigen::Map<const Eigen::VectorXd>(c.vectoring_rad, n);
    model::ComputeKinematics(desc_, *kin_, q, phi);
    const Eigen::Matrix3d R_WC =
        Eigen::Quaterniond(last_state_.q_WC[0], last_state_.q_WC[1], last_state_.q_WC[2], last_state_.q_WC[3])
            .normalized()
            .toRotationMatrix();
    for (int i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(i);
      const Eigen::Vector3d dir =
          R_WC * kin_->R_CL[k] * model::RotorDirectionInLink(desc_.links[k].rotor.tilt_rad, phi[i]);
      stats_.max_downward_thrust_N = std::max(stats_.max_downward_thrust_N, -c.thrust_N[i] * dir.z());
    }
  }
  last_cmd_ = c;
  have_cmd_ = true;
}

}  // namespace delta::tools
