#include "delta/mode_supervisor/flight_state_machine.hpp"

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
}

bool FlightStateMachine::Update(double t, const SupervisorInputs& in, Request req, std::string* error) {
  auto refuse = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  const bool flying = state_ == delta_msg_FS_TAKEOFF || state_ == delta_msg_FS_HOVER || state_ == delta_msg_FS_LAND;
  // Failsafes first: they win over any request.
  if (flying && !in.estimator_healthy) Go(delta_msg_FS_FORCE_LANDING, t, "failsafe: estimator unhealthy (" + in.estimator_reason + ")");
  else if (flying && !in.allocator_alive) Go(delta_msg_FS_FORCE_LANDING, t, "failsafe: flight allocator command stale");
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
      target_ = in.p_W + Eigen::Vector3d(0, 0, p_.takeoff_height_m);
      Go(delta_msg_FS_TAKEOFF, t, "takeoff requested");
      break;
    case Request::kLand:
      if (state_ != delta_msg_FS_HOVER && state_ != delta_msg_FS_TAKEOFF) return refuse("land: not flying");
      target_ = in.p_W;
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
  switch (state_) {
    case delta_msg_FS_START:
      if (dt_state >= p_.arm_delay_s) Go(delta_msg_FS_ARM_ON, t, "board informed; motors armed");
      break;
    case delta_msg_FS_TAKEOFF: {
      const bool conv = std::abs(in.p_W.z() - target_.z()) < p_.z_convergent_thresh_m && (in.p_W - target_).head<2>().norm() < p_.xy_convergent_thresh_m;
      if (conv && converged_since_ < 0) converged_since_ = t;
      if (!conv) converged_since_ = -1;
      if (conv && t - converged_since_ >= p_.hover_convergent_duration_s) Go(delta_msg_FS_HOVER, t, "takeoff height reached");
      break;
    }
    case delta_msg_FS_LAND: {
      target_.z() += p_.land_descend_vel_mps * 0.01;  // the supervisor runs at 100 Hz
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
