#include "delta/supervision/ground_mode_machine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "delta/control/allocation_frame.hpp"
#include "delta/core/interval.hpp"
#include "delta/model/kinematics.hpp"
#include "delta/msg/reflect.hpp"

namespace delta::supervision {

namespace {

Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

Eigen::Matrix3d FromRpy(const Eigen::Vector3d& rpy) { return model::RotationFromRpy(rpy.x(), rpy.y(), rpy.z()); }

std::string Fmt(const char* f, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

GroundModeMachine::GroundModeMachine(GroundParams p) : p_(p) {}

bool GroundModeMachine::lying(const Eigen::Matrix3d& R_WB) const {
  return control::PlaneTilt(R_WB) < p_.lying_thresh_rad;
}

Eigen::Vector3d GroundModeMachine::AttitudeError(const Eigen::Matrix3d& R_WB, const BaselinkReference& ref) {
  const Eigen::Matrix3d E = Rz(ref.rpy.z()).transpose() * R_WB * FromRpy(ref.rpy).transpose() * Rz(ref.rpy.z());
  const Eigen::AngleAxisd aa(E);
  return aa.angle() * aa.axis();
}

double GroundModeMachine::FallenLean(const Eigen::Matrix3d& R_WB) const {
  if (!stood_ || (mode_ != delta_msg_GM_STANDING && mode_ != delta_msg_GM_ROLLING)) return 0.0;
  const double lean = std::abs(control::PlaneTilt(R_WB) - M_PI / 2);
  return lean > p_.fallen_rad ? lean : 0.0;
}

bool GroundModeMachine::Standing(double t, const Eigen::Matrix3d& R_WB) const {
  return mode_ == delta_msg_GM_STANDING && t - t0_ >= profile_.duration() &&
         std::abs(control::PlaneTilt(R_WB) - M_PI / 2) < p_.standing_converged_rad;
}

bool GroundModeMachine::Stand(core::Time now, const Eigen::Matrix3d& R_WB, std::string* error) {
  const double t = now.seconds();
  if (mode_ != delta_msg_GM_FLYING && !(mode_ == delta_msg_GM_DOWN && lying(R_WB))) {
    *error = std::string("stand: only lying on the ground (now ") + std::string(msg::EnumName(mode_)) + ")";
    return false;
  }
  const Eigen::Vector3d rpy = model::RpyFromRotation(R_WB);
  profile_ = control::StandUpProfile(rpy.x(), M_PI / 2, p_.stand_duration_s, p_.stand_shape);
  t0_ = last_t_ = t;
  ref_ = BaselinkReference{};
  ref_.rpy = Eigen::Vector3d(rpy.x(), 0.0, rpy.z());
  mode_ = delta_msg_GM_STANDING;
  stood_ = false;
  reason_ = "stand requested";
  return true;
}

bool GroundModeMachine::Roll(core::Time now, double pitch_rate, double yaw_rate, const Eigen::Matrix3d& R_WB,
                             std::string* error) {
  const double t = now.seconds();
  if (!std::isfinite(pitch_rate) || std::abs(pitch_rate) > p_.max_pitch_rate_radps) {
    *error = Fmt("roll: pitch rate %g rad/s outside +-%g rad/s", pitch_rate, p_.max_pitch_rate_radps);
    return false;
  }
  if (!std::isfinite(yaw_rate) || std::abs(yaw_rate) > p_.max_yaw_rate_radps) {
    *error = Fmt("roll: yaw rate %g rad/s outside +-%g rad/s", yaw_rate, p_.max_yaw_rate_radps);
    return false;
  }
  if (mode_ != delta_msg_GM_ROLLING && !Standing(t, R_WB)) {
    *error = mode_ == delta_msg_GM_STANDING
                 ? Fmt("roll: not standing yet (link plane at %.3f rad, stand-up %.1f s in)", control::PlaneTilt(R_WB),
                       t - t0_)
                 : std::string("roll: stand first (now ") + std::string(msg::EnumName(mode_)) + ")";
    return false;
  }
  ref_.rpy.x() = M_PI / 2;
  ref_.rate.setZero();
  ref_.acc.setZero();
  pitch_rate_ = pitch_rate;
  yaw_rate_ = yaw_rate;
  last_t_ = t;
  manipulating_ = false;
  mode_ = delta_msg_GM_ROLLING;
  reason_ = Fmt("rolling at %g rad/s pitch, %g rad/s yaw", pitch_rate, yaw_rate);
  return true;
}

bool GroundModeMachine::Down(core::Time now, const Eigen::Matrix3d& R_WB, std::string* error) {
  const double t = now.seconds();
  if (mode_ != delta_msg_GM_ROLLING && !Standing(t, R_WB)) {
    *error = std::string("down: only standing or rolling (now ") + std::string(msg::EnumName(mode_)) + ")";
    return false;
  }
  // Rz(yaw) Ry(pitch) Rx(pi/2) = Rz(yaw) Rx(pi/2) Rz(-pitch): tilt about the heading's x, keep the spin.
  down_yaw_ = ref_.rpy.z();
  down_spin_ = -ref_.rpy.y();
  profile_ = control::StandUpProfile(M_PI / 2, 0.0, p_.stand_duration_s, p_.stand_shape);
  t0_ = last_t_ = t;
  rest_from_s_ = 1e18;
  manipulating_ = false;
  mode_ = delta_msg_GM_DOWN;
  reason_ = "down requested";
  return true;
}

bool GroundModeMachine::Manipulate(core::Time now, double pitch, double pitch_rate, double yaw, double yaw_rate,
                                   const Eigen::Matrix3d& R_WB, std::string* error) {
  const double t = now.seconds();
  if (!std::isfinite(pitch) || !std::isfinite(yaw) || !std::isfinite(pitch_rate) || !std::isfinite(yaw_rate)) {
    *error = "manipulation: a non-finite baselink reference";
    return false;
  }
  if (mode_ != delta_msg_GM_ROLLING && !Standing(t, R_WB)) {
    *error = mode_ == delta_msg_GM_STANDING
                 ? std::string("manipulation: not standing yet (stand-up in progress)")
                 : std::string("manipulation: stand first (now ") + std::string(msg::EnumName(mode_)) + ")";
    return false;
  }
  // Rate limits against the previous reference: 2 ticks of slack for the setpoint's jitter.
  const double since = manipulating_ ? std::max(t - manipulated_at_s_, 0.0) + 0.02 : 0.02;
  const double dpitch = std::remainder(pitch - ref_.rpy.y(), 2 * M_PI),
               dyaw = std::remainder(yaw - ref_.rpy.z(), 2 * M_PI);
  if (std::abs(dpitch) > p_.max_pitch_rate_radps * since || std::abs(dyaw) > p_.max_yaw_rate_radps * since) {
    *error = Fmt("manipulation: baselink step of %.3f rad pitch, %.3f rad yaw", dpitch, dyaw) +
             Fmt(" in %.3f s exceeds the rolling rate limits (%.2f rad/s)", since, p_.max_pitch_rate_radps);
    return false;
  }
  ref_.rpy = Eigen::Vector3d(M_PI / 2, ref_.rpy.y() + dpitch, ref_.rpy.z() + dyaw);
  ref_.rate = Eigen::Vector3d(0, pitch_rate, yaw_rate);
  ref_.acc.setZero();
  pitch_rate_ = yaw_rate_ = 0.0;
  manipulated_at_s_ = last_t_ = t;
  if (!manipulating_) reason_ = "manipulating: baselink pitch and yaw from the whole-body IK";
  manipulating_ = true;
  mode_ = delta_msg_GM_ROLLING;
  return true;
}

bool GroundModeMachine::Fly(const Eigen::Matrix3d& R_WB, std::string* error) {
  if (mode_ == delta_msg_GM_FLYING) {
    *error = "fly: already flying (no ground mode)";
    return false;
  }
  if (mode_ != delta_msg_GM_DOWN || !lying(R_WB)) {
    *error = Fmt("fly: lie down first (link plane at %.3f rad from horizontal, limit %.3f)", control::PlaneTilt(R_WB),
                 p_.lying_thresh_rad);
    return false;
  }
  mode_ = delta_msg_GM_FLYING;
  reason_ = "fly requested";
  return true;
}

double GroundModeMachine::thrust_scale(core::Time now) const {
  const double t = now.seconds();
  if (mode_ != delta_msg_GM_DOWN) return 1.0;
  const double from = std::min(rest_from_s_, t0_ + profile_.duration());
  return std::clamp(1.0 - (t - from) / p_.rest_ramp_s, 0.0, 1.0);
}

void GroundModeMachine::Rest(core::Time now) {
  const double t = now.seconds();
  if (mode_ == delta_msg_GM_DOWN) rest_from_s_ = std::min(rest_from_s_, t);
}

void GroundModeMachine::Abort(const std::string& why) {
  manipulating_ = false;
  mode_ = delta_msg_GM_FLYING;
  reason_ = why;
}

BaselinkReference GroundModeMachine::Update(core::Time now, const Eigen::Matrix3d& R_WB) {
  const double t = now.seconds();
  interval_problem_ = core::ImplausibleInterval(t - last_t_, kMaxStepS, "ground mode machine");
  if (!interval_problem_.empty()) interval_problem_ += t < last_t_ ? ": taken as zero" : ": integrated as it is";
  const double dt = std::max(0.0, t - last_t_);
  last_t_ = t;
  stood_ = stood_ || mode_ == delta_msg_GM_ROLLING || Standing(t, R_WB);
  switch (mode_) {
    case delta_msg_GM_STANDING: {
      const auto s = profile_.At(t - t0_);
      ref_.rpy.x() = s.angle;
      ref_.rate = Eigen::Vector3d(s.rate, 0, 0);
      ref_.acc = Eigen::Vector3d(s.acceleration, 0, 0);
      break;
    }
    case delta_msg_GM_ROLLING: {
      if (manipulating_) break;  // the IK's reference holds until its next setpoint
      // The targets run ahead only while the wheel keeps up, so that a stalled robot is not
      // handed an ever larger error.
      const bool keeping_up = std::abs(AttitudeError(R_WB, ref_).y()) < p_.pitch_update_thresh_rad;
      if (keeping_up) {
        ref_.rpy.y() += pitch_rate_ * dt;
        ref_.rpy.z() += yaw_rate_ * dt;
      }
      ref_.rate = keeping_up ? Eigen::Vector3d(0, pitch_rate_, yaw_rate_) : Eigen::Vector3d::Zero();
      ref_.acc.setZero();
      break;
    }
    case delta_msg_GM_DOWN: {
      // No feed-forward rates: the tilt-back rotation has no Euler-rate form that stays regular
      // at every in-plane angle; feedback alone follows the slow profile.
      const double tilt = profile_.At(t - t0_).angle;
      ref_.rpy = model::RpyFromRotation(Rz(down_yaw_) * Rx(tilt) * Rz(down_spin_));
      ref_.rate.setZero();
      ref_.acc.setZero();
      break;
    }
    default:
      break;
  }
  return ref_;
}

}  // namespace delta::supervision
