#include "delta/mode_supervisor/flight_state_machine.hpp"

#include <algorithm>
#include <cmath>

namespace delta::supervisor {

bool FlightStateMachine::motors_armed() const {
  return state_ == delta_msg_FS_ARM_ON || state_ == delta_msg_FS_TAKEOFF || state_ == delta_msg_FS_HOVER || state_ == delta_msg_FS_LAND ||
         state_ == delta_msg_FS_FORCE_LANDING;
}

void FlightStateMachine::Go(delta_msg_FlightState s, double t, std::string why) {
  state_ = s;
  entered_s_ = t;
  converged_since_ = -1.0;
  reason_ = std::move(why);
  goal_.reset();
  track_stamp_s_ = -1e9;
  teleop_active_ = false;
  target_.v.setZero();
  target_.a.setZero();
}

bool FlightStateMachine::Teleop(double t, const Eigen::Vector3d& v_W, double yaw_rate, std::string* error) {
  if (state_ != delta_msg_FS_HOVER) {
    if (error) *error = "teleop: only while hovering";
    return false;
  }
  if (!v_W.allFinite() || !std::isfinite(yaw_rate)) {
    if (error) *error = "teleop: command is not finite";
    return false;
  }
  goal_.reset();
  track_stamp_s_ = -1e9;
  teleop_active_ = true;
  teleop_stamp_s_ = t;
  target_.v = v_W;
  target_.a.setZero();
  teleop_yaw_rate_ = yaw_rate;
  return true;
}

void FlightStateMachine::ReleaseTeleop() {
  teleop_active_ = false;
  target_.v.setZero();
  teleop_yaw_rate_ = 0.0;
}

bool FlightStateMachine::Goto(const Eigen::Vector3d& goal, std::optional<double> yaw, std::string* error) {
  if (state_ != delta_msg_FS_HOVER) {
    if (error) *error = "goto: only while hovering";
    return false;
  }
  if (!goal.allFinite() || (yaw && !std::isfinite(*yaw))) {
    if (error) *error = "goto: target is not finite";
    return false;
  }
  goal_ = goal;
  track_stamp_s_ = -1e9;
  if (yaw) target_.yaw = *yaw;
  return true;
}

bool FlightStateMachine::Track(double t, const Setpoint& s, std::string* error) {
  if (state_ != delta_msg_FS_HOVER) {
    if (error) *error = "trajectory: only while hovering";
    return false;
  }
  if (!s.p.allFinite() || !s.v.allFinite() || !s.a.allFinite() || !std::isfinite(s.yaw)) {
    if (error) *error = "trajectory: sample is not finite";
    return false;
  }
  goal_.reset();
  target_ = s;
  track_stamp_s_ = t;
  return true;
}

void FlightStateMachine::MoveReference(double t, double dt) {
  if (teleop_active_) {
    // Integrate the operator's velocity; the feed-forward is that velocity.
    target_.p += target_.v * dt;
    target_.yaw = std::remainder(target_.yaw + teleop_yaw_rate_ * dt, 2.0 * M_PI);
  } else if (goal_) {
    const Eigen::Vector3d d = *goal_ - target_.p;
    const double step = p_.goto_speed_mps * dt;
    if (d.norm() <= step) {
      target_.p = *goal_;
      target_.v.setZero();
      goal_.reset();
    } else {
      target_.v = d.normalized() * p_.goto_speed_mps;
      target_.p += d.normalized() * step;
    }
    target_.a.setZero();
  } else if (t - track_stamp_s_ > p_.track_timeout_s) {
    target_.v.setZero();
    target_.a.setZero();
  }
}

bool FlightStateMachine::Update(double t, const SupervisorInputs& in, Request req, std::string* error) {
  auto refuse = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  const bool flying = state_ == delta_msg_FS_TAKEOFF || state_ == delta_msg_FS_HOVER || state_ == delta_msg_FS_LAND;
  // Failsafes first: they win over any request.
  if (flying && !in.estimator_healthy) Go(delta_msg_FS_FORCE_LANDING, t, "failsafe: estimator unhealthy (" + in.estimator_reason + ")");
  else if (flying && !in.allocator_alive) Go(delta_msg_FS_FORCE_LANDING, t, "failsafe: " + in.allocator_reason);
  // The operator's link died while it had control: nobody steers any more, land here.
  else if (state_ == delta_msg_FS_HOVER && teleop_active_ && t - teleop_stamp_s_ > p_.teleop_timeout_s) {
    target_.p = in.p_W;
    Go(delta_msg_FS_LAND, t, "failsafe: teleop lost while it had control, landing");
  }
  // A low battery still flies under control: land where we are rather than drop.
  else if ((state_ == delta_msg_FS_HOVER || state_ == delta_msg_FS_TAKEOFF) && in.battery_low) {
    target_.p = in.p_W;
    Go(delta_msg_FS_LAND, t, "failsafe: battery low, landing");
  }
  switch (req) {
    case Request::kNone: break;
    case Request::kArm:
      if (state_ != delta_msg_FS_ARM_OFF) return refuse("arm: already armed or flying");
      if (!in.estimator_healthy) return refuse("arm: estimator unhealthy (" + in.estimator_reason + ")");
      Go(delta_msg_FS_START, t, "arm requested");
      break;
    case Request::kDisarm:
      if (flying) return refuse("disarm: flying; land first (or force-land)");
      Go(delta_msg_FS_ARM_OFF, t, "disarm requested");
      break;
    case Request::kTakeoff:
      if (state_ != delta_msg_FS_ARM_ON) return refuse("takeoff: arm first");
      target_.p = in.p_W + Eigen::Vector3d(0, 0, p_.takeoff_height_m);
      target_.yaw = in.yaw;
      Go(delta_msg_FS_TAKEOFF, t, "takeoff requested");
      break;
    case Request::kLand:
      if (state_ != delta_msg_FS_HOVER && state_ != delta_msg_FS_TAKEOFF) return refuse("land: not flying");
      target_.p = in.p_W;
      Go(delta_msg_FS_LAND, t, "land requested");
      break;
    case Request::kForceLand:
      if (!motors_armed()) return refuse("force-land: motors not armed");
      Go(delta_msg_FS_FORCE_LANDING, t, "force landing requested");
      break;
    case Request::kHalt:
      Go(delta_msg_FS_ARM_OFF, t, "halt requested: motors stopped");
      break;
  }
  const double dt_state = t - entered_s_;
  // Ramps use the real step (the supervisor may be triggered by the allocator), bounded so that a
  // pause does not become a jump.
  const double dt = std::clamp(t - last_update_s_, 0.0, 0.05);
  last_update_s_ = t;
  switch (state_) {
    case delta_msg_FS_START:
      if (dt_state >= p_.arm_delay_s) Go(delta_msg_FS_ARM_ON, t, "board informed; motors armed");
      break;
    case delta_msg_FS_TAKEOFF: {
      const bool conv = std::abs(in.p_W.z() - target_.p.z()) < p_.z_convergent_thresh_m && (in.p_W - target_.p).head<2>().norm() < p_.xy_convergent_thresh_m;
      if (conv && converged_since_ < 0) converged_since_ = t;
      if (!conv) converged_since_ = -1;
      if (conv && t - converged_since_ >= p_.hover_convergent_duration_s) Go(delta_msg_FS_HOVER, t, "takeoff height reached");
      break;
    }
    case delta_msg_FS_HOVER:
      MoveReference(t, dt);
      break;
    case delta_msg_FS_LAND: {
      target_.p.z() += p_.land_descend_vel_mps * dt;
      const bool still = std::abs(in.v_W.z()) < p_.land_vel_convergent_thresh_mps && dt_state > 1.0;
      if (still && converged_since_ < 0) converged_since_ = t;
      if (!still) converged_since_ = -1;
      if (still && t - converged_since_ >= p_.land_check_duration_s) Go(delta_msg_FS_STOP, t, "landed");
      break;
    }
    case delta_msg_FS_STOP:
      Go(delta_msg_FS_ARM_OFF, t, "landed: motors stopped");
      break;
    case delta_msg_FS_FORCE_LANDING:
    {
      // The board ramps the thrust down itself; once at rest, stop. Without a healthy estimator
      // (mocap lost: its velocity drifts on the IMU alone) the IMU's own reading decides.
      const bool still = in.estimator_healthy ? std::abs(in.v_W.z()) < p_.land_vel_convergent_thresh_mps : in.imu_at_rest;
      if (still && converged_since_ < 0) converged_since_ = t;
      if (!still) converged_since_ = -1;
      if (dt_state > p_.force_landing_to_halt_s && still && t - converged_since_ >= p_.land_check_duration_s)
        Go(delta_msg_FS_ARM_OFF, t, in.estimator_healthy ? "force landing finished: at rest" : "force landing finished: at rest (IMU)");
      break;
    }
    default:
      break;
  }
  return true;
}

}  // namespace delta::supervisor
