#include "delta/supervision/flight_state_machine.hpp"

#include <algorithm>
#include <cmath>

#include "delta/core/interval.hpp"

namespace delta::supervision {

bool FlightStateMachine::motors_armed() const {
  return state_ == delta_msg_FS_ARM_ON || state_ == delta_msg_FS_TAKEOFF || state_ == delta_msg_FS_HOVER ||
         state_ == delta_msg_FS_LAND || state_ == delta_msg_FS_STOP || state_ == delta_msg_FS_FORCE_LANDING;
}

bool FlightStateMachine::hold_integrators() const {
  return (state_ == delta_msg_FS_TAKEOFF && !airborne_) || state_ == delta_msg_FS_STOP;
}

double FlightStateMachine::thrust_scale() const {
  if (state_ != delta_msg_FS_STOP) return 1.0;
  return std::clamp(1.0 - (last_update_s_ - entered_s_) / p_.stop_ramp_s, 0.0, 1.0);
}

double FlightStateMachine::HeightAboveFloor(const SupervisorInputs& in) const {
  if (std::isfinite(in.contact_z_m) && std::isfinite(floor_contact_z_)) return in.contact_z_m - floor_contact_z_;
  return in.p_W.z() - floor_cog_z_;
}

void FlightStateMachine::StartLand(double t, const SupervisorInputs& in, const std::string& why) {
  // From where the robot is (x, y, and z as the descent's start), the current yaw target kept.
  target_.p = in.p_W;
  hover_thrust_N_ = std::isfinite(in.thrust_N) && in.thrust_N > 0 ? in.thrust_N : NAN;
  touchdown_.Reset();
  Go(delta_msg_FS_LAND, t, why);
  land_deadline_s_ = t + std::max(0.0, HeightAboveFloor(in)) / std::abs(p_.land_descend_vel_mps) + p_.land_timeout_s;
}

void FlightStateMachine::StartTakeoff(double t, const SupervisorInputs& in) {
  // The floor is where the robot rests now: touchdown is measured against it.
  floor_contact_z_ = in.contact_z_m;
  floor_cog_z_ = in.p_W.z();
  airborne_ = false;
  const double climb_s =
      std::max(1.875 * p_.takeoff_height_m / p_.takeoff_climb_speed_mps, 0.5);  // peak of min-jerk: 1.875 h / T
  climb_.emplace(in.p_W.z(), in.p_W.z() + p_.takeoff_height_m, climb_s, control::StandUpShape::kMinimumJerk);
  target_.p = in.p_W;
  target_.yaw = in.yaw;
  Go(delta_msg_FS_TAKEOFF, t, "takeoff requested");
}

void FlightStateMachine::UpdateTakeoff(double t, const SupervisorInputs& in) {
  const auto z = climb_->At(t - entered_s_);
  target_.p.z() = z.angle;
  target_.v = Eigen::Vector3d(0, 0, z.rate);
  target_.a = Eigen::Vector3d(0, 0, z.acceleration);
  airborne_ = airborne_ || in.p_W.z() - floor_cog_z_ > p_.airborne_height_m;
  const bool climbed = t - entered_s_ >= climb_->duration();
  const bool conv = climbed && std::abs(in.p_W.z() - target_.p.z()) < p_.z_convergent_thresh_m &&
                    (in.p_W - target_.p).head<2>().norm() < p_.xy_convergent_thresh_m;
  if (conv && converged_since_ < 0) converged_since_ = t;
  if (!conv) converged_since_ = -1;
  if (conv && t - converged_since_ >= p_.hover_convergent_duration_s)
    Go(delta_msg_FS_HOVER, t, "takeoff height reached");
}

void FlightStateMachine::UpdateLand(core::Time now, double dt, const SupervisorInputs& in) {
  const double t = now.seconds();
  if (std::isnan(hover_thrust_N_) && std::isfinite(in.thrust_N) && in.thrust_N > 0) hover_thrust_N_ = in.thrust_N;
  // Down at the landing speed, but never further below the robot than the lead: on the floor the
  // error stays bounded instead of growing until the controller asks the rotors to pull down.
  target_.p.z() = std::max(target_.p.z() + p_.land_descend_vel_mps * dt, in.p_W.z() - p_.land_lead_m);
  target_.v = Eigen::Vector3d(0, 0, p_.land_descend_vel_mps);
  target_.a.setZero();
  target_.yaw_rate = target_.yaw_acc = 0.0;
  TouchdownSignals sig;
  sig.height_m = HeightAboveFloor(in);
  sig.v_z_mps = in.v_W.z();
  sig.imu_at_rest = in.imu_at_rest;
  sig.thrust_ratio = std::isfinite(hover_thrust_N_) && std::isfinite(in.thrust_N) ? in.thrust_N / hover_thrust_N_ : 1.0;
  std::string why;
  if (touchdown_.Update(now, sig, &why)) {
    Go(delta_msg_FS_STOP, t, why + "; thrust to idle");
    return;
  }
  if (t < land_deadline_s_) return;
  char b[200];
  if (std::abs(in.v_W.z()) < p_.land_vel_convergent_thresh_mps && in.imu_at_rest) {
    std::snprintf(b, sizeof b, "landing blocked: at rest %.3f m above the take-off floor after %.1f s; thrust to idle",
                  sig.height_m, t - entered_s_);
    Go(delta_msg_FS_STOP, t, b);
  } else {
    std::snprintf(b, sizeof b,
                  "landing did not touch down within %.1f s (%.3f m above the floor, %.3f m/s): force landing",
                  t - entered_s_, sig.height_m, in.v_W.z());
    Go(delta_msg_FS_FORCE_LANDING, t, b);
  }
}

void FlightStateMachine::Go(delta_msg_FlightState s, double t, std::string why) {
  state_ = s;
  adopted_ = false;
  entered_s_ = t;
  converged_since_ = -1.0;
  reason_ = std::move(why);
  goal_.reset();
  track_stamp_s_ = -1e9;
  teleop_active_ = false;
  target_.v.setZero();
  target_.a.setZero();
}

bool FlightStateMachine::AdoptArmedBoard(core::Time now, delta_msg_BoardArmState board, bool on_frames) {
  const double t = now.seconds();
  if (state_ != delta_msg_FS_ARM_OFF || (board != delta_msg_BOARD_ARMED && board != delta_msg_BOARD_FORCE_LANDING))
    return false;
  if (on_frames) {
    Go(delta_msg_FS_ARM_OFF, t,
       std::string("board found ") + (board == delta_msg_BOARD_ARMED ? "armed" : "force landing") +
           " at supervisor start-up, the robot on its frames: motors stopped");
    return true;
  }
  Go(delta_msg_FS_FORCE_LANDING, t,
     std::string("board found ") + (board == delta_msg_BOARD_ARMED ? "armed" : "force landing") +
         " at supervisor start-up: force landing, disarm at rest");
  // The board has been landing since the predecessor died (its stream went stale 200 ms after):
  // the rest check alone decides, without the minimum time in FORCE_LANDING.
  adopted_ = true;
  return true;
}

bool FlightStateMachine::Teleop(core::Time now, const Eigen::Vector3d& v_W, double yaw_rate, std::string* error) {
  const double t = now.seconds();
  if (state_ != delta_msg_FS_HOVER) {
    // Centred sticks outside hover (the dead-man held in a chord, lying) ask for nothing: no
    // refusal to report.
    if (error && !(v_W.isZero() && yaw_rate == 0.0)) *error = "teleop: only while hovering";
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

void FlightStateMachine::TeleopAlive(core::Time now) {
  if (state_ != delta_msg_FS_HOVER) return;
  teleop_active_ = true;
  teleop_stamp_s_ = now.seconds();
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

bool FlightStateMachine::Track(core::Time now, const Setpoint& s, std::string* error) {
  const double t = now.seconds();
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
  // Only a fresh stream carries a yaw feed-forward.
  if (teleop_active_ || goal_) target_.yaw_rate = target_.yaw_acc = 0.0;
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
    target_.yaw_rate = target_.yaw_acc = 0.0;
  }
}

bool FlightStateMachine::Update(core::Time now, const SupervisorInputs& in, Request req, std::string* error) {
  const double t = now.seconds();
  // Flying as the tick found it: a failsafe of this tick does not make a disarm acceptable.
  const bool flying = state_ == delta_msg_FS_TAKEOFF || state_ == delta_msg_FS_HOVER || state_ == delta_msg_FS_LAND;
  ApplyFailsafes(t, in, flying);
  if (!ApplyRequest(t, in, req, flying, error)) return false;
  Advance(now, in);
  return true;
}

// Failsafes first: they win over any request.
void FlightStateMachine::ApplyFailsafes(double t, const SupervisorInputs& in, bool flying) {
  if (flying && !in.estimator_healthy)
    Go(delta_msg_FS_FORCE_LANDING, t, "failsafe: estimator unhealthy (" + in.estimator_reason + ")");
  else if (flying && !in.allocator_alive)
    Go(delta_msg_FS_FORCE_LANDING, t, "failsafe: " + in.allocator_reason);
  else if ((flying || state_ == delta_msg_FS_STOP) && in.board_arm == delta_msg_BOARD_FORCE_LANDING) {
    Go(delta_msg_FS_FORCE_LANDING, t,
       "failsafe: the board is force landing (its own failsafe or the bridge's); following it");
  } else if ((state_ == delta_msg_FS_ARM_ON || state_ == delta_msg_FS_START) &&
             in.board_arm == delta_msg_BOARD_FORCE_LANDING) {
    Go(delta_msg_FS_ARM_OFF, t, "failsafe: the board is force landing on the ground: motors stopped");
  }
  // The operator's link died while it had control: nobody steers any more, land here.
  else if (state_ == delta_msg_FS_HOVER && teleop_active_ && t - teleop_stamp_s_ > p_.teleop_timeout_s) {
    StartLand(t, in, "failsafe: teleop lost while it had control, landing");
  }
  // A low battery still flies under control: land where we are rather than drop.
  else if ((state_ == delta_msg_FS_HOVER || state_ == delta_msg_FS_TAKEOFF) && in.battery_low) {
    StartLand(t, in, "failsafe: battery low, landing");
  }
}

bool FlightStateMachine::ApplyRequest(double t, const SupervisorInputs& in, Request req, bool flying,
                                      std::string* error) {
  auto refuse = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  switch (req) {
    case Request::kNone:
      break;
    case Request::kArm:
      if (state_ != delta_msg_FS_ARM_OFF) return refuse("arm: already armed or flying");
      // The pre-arm checks name the board before the estimator (a refused IMU topic starves both).
      if (!in.prearm_failure.empty()) return refuse("arm: pre-arm check failed: " + in.prearm_failure);
      if (!in.estimator_healthy) return refuse("arm: estimator unhealthy (" + in.estimator_reason + ")");
      Go(delta_msg_FS_START, t, "arm requested");
      break;
    case Request::kDisarm:
      if (flying) return refuse("disarm: flying; land first (or force-land)");
      Go(delta_msg_FS_ARM_OFF, t, "disarm requested");
      break;
    case Request::kTakeoff:
      if (state_ != delta_msg_FS_ARM_ON) return refuse("takeoff: arm first");
      StartTakeoff(t, in);
      break;
    case Request::kLand:
      if (state_ != delta_msg_FS_HOVER && state_ != delta_msg_FS_TAKEOFF) return refuse("land: not flying");
      StartLand(t, in, "land requested");
      break;
    case Request::kForceLand:
      if (!motors_armed()) return refuse("force-land: motors not armed");
      Go(delta_msg_FS_FORCE_LANDING, t, "force landing requested");
      break;
    case Request::kHalt:
      Go(delta_msg_FS_ARM_OFF, t, "halt requested: motors stopped");
      break;
  }
  return true;
}

void FlightStateMachine::Advance(core::Time now, const SupervisorInputs& in) {
  const double t = now.seconds();
  const double dt_state = t - entered_s_;
  // Ramps use the real step (the supervisor may be triggered by the allocator), bounded so that a
  // pause does not become a jump; a bounded step is reported.
  interval_problem_ =
      updated_ ? core::ImplausibleInterval(t - last_update_s_, kMaxStepS, "flight state machine") : std::string();
  if (!interval_problem_.empty())
    interval_problem_ += t < last_update_s_ ? ": taken as zero" : ": the reference moved as in 0.05 s";
  const double dt = std::clamp(t - last_update_s_, 0.0, kMaxStepS);
  last_update_s_ = t;
  updated_ = true;
  switch (state_) {
    case delta_msg_FS_START:
      if (dt_state >= p_.arm_delay_s) Go(delta_msg_FS_ARM_ON, t, "board informed; motors armed");
      break;
    case delta_msg_FS_TAKEOFF:
      UpdateTakeoff(t, in);
      break;
    case delta_msg_FS_HOVER:
      MoveReference(t, dt);
      break;
    case delta_msg_FS_LAND:
      UpdateLand(now, dt, in);
      break;
    case delta_msg_FS_STOP:
      if (dt_state >= p_.stop_ramp_s) Go(delta_msg_FS_ARM_OFF, t, "landed: motors stopped");
      break;
    case delta_msg_FS_FORCE_LANDING: {
      // The board ramps the thrust down itself; once at rest, stop. Without a healthy estimator
      // (mocap lost: its velocity drifts on the IMU alone) the IMU's own reading decides.
      // The IMU alone: with no command the board descends on its thrust ramp (the bridge's
      // FORCE_LANDING, or its own failsafe), below the weight after ~0.2 s, so an IMU reading
      // rest for 0.5 s (after 1 s in FORCE_LANDING) is on the floor. The estimator is no judge
      // here: after an IMU gap (a bridge hang or restart) its velocity swung by up to 2.7 m/s
      // and its position drifted 10 cm for seconds on a robot resting on the floor, which kept
      // the board at its landing thrust for 2.4 s.
      const bool still = in.imu_at_rest;
      if (still && converged_since_ < 0) converged_since_ = t;
      if (!still) converged_since_ = -1;
      if ((adopted_ || dt_state > p_.force_landing_to_halt_s) && still &&
          t - converged_since_ >= p_.land_check_duration_s)
        Go(delta_msg_FS_ARM_OFF, t,
           in.estimator_healthy ? "force landing finished: at rest" : "force landing finished: at rest (IMU)");
      break;
    }
    default:
      break;
  }
}

}  // namespace delta::supervision
