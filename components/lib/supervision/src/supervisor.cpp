#include "delta/supervision/supervisor.hpp"

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "delta/control/allocation_frame.hpp"
#include "delta/msg/reflect.hpp"
#include "delta/supervision/board_arm_state.hpp"

namespace delta::supervision {

namespace {

// Thresholds a few times the twin's (and a typical MEMS IMU's) noise plus bias.
bool ImuAtRest(const msg::ImuSample& m) {
  const Eigen::Vector3d acc(m.acc_mps2[0], m.acc_mps2[1], m.acc_mps2[2]),
      gyro(m.gyro_radps[0], m.gyro_radps[1], m.gyro_radps[2]);
  return m.acc_valid && m.gyro_valid && std::abs(acc.norm() - 9.80665) < 0.4 && gyro.norm() < 0.05;
}

double YawOf(const double* q_wxyz) {
  const double w = q_wxyz[0], x = q_wxyz[1], y = q_wxyz[2], z = q_wxyz[3];
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

}  // namespace

Supervisor::Supervisor(SupervisorConfig config, model::RobotDescription description)
    : config_(config),
      desc_(std::move(description)),
      sm_(config_.flight),
      gm_(config_.ground),
      blend_(config_.handover_s),
      grasp_(config_.grasp) {}

bool Supervisor::flying() const {
  // STOP: touched down, the flight allocator's thrust ramps to idle.
  const auto fs = sm_.state();
  return fs == delta_msg_FS_TAKEOFF || fs == delta_msg_FS_HOVER || fs == delta_msg_FS_LAND || fs == delta_msg_FS_STOP;
}

Eigen::Matrix3d Supervisor::MeasuredAttitude(const SupervisorFrame& f) const {
  const auto& s = *f.state.value;
  return Eigen::Quaterniond(s.q_WB[0], s.q_WB[1], s.q_WB[2], s.q_WB[3]).normalized().toRotationMatrix();
}

SupervisorOutput Supervisor::Step(const SupervisorFrame& frame) {
  SupervisorOutput out;
  const Tick k{frame, ReadInputs(frame), out};
  const bool board_known = BoardKnownAtStartUp(k);
  const auto state_before = sm_.state();
  const auto ground_before = gm_.mode();
  const bool handled = HandleRequests(k);
  FollowTrajectory(k);
  FollowManipulation(k);
  HandleTeleop(k);
  if (!handled) sm_.Update(frame.now, k.in, Request::kNone, nullptr);
  if (!sm_.interval_problem().empty()) k.Log(LogLine::Level::kWarn, sm_.interval_problem());
  // An allocator's failure count starts from zero when it takes control.
  if (sm_.state() == delta_msg_FS_TAKEOFF && state_before != delta_msg_FS_TAKEOFF) failed_allocations_ = 0;
  if (gm_.mode() == delta_msg_GM_STANDING && ground_before == delta_msg_GM_FLYING) failed_ground_allocations_ = 0;
  SuperviseGround(k);
  SuperviseGrasp(k);
  if (board_known) out.board = BoardCommand(k);
  // Every transition in the log, failsafes as warnings (a user reading the log after a drill).
  if (sm_.state() != state_before) {
    const bool bad = sm_.state() == delta_msg_FS_FORCE_LANDING || sm_.reason().rfind("failsafe", 0) == 0;
    k.Log(bad ? LogLine::Level::kWarn : LogLine::Level::kInfo, std::string(msg::EnumName(state_before)) + " -> " +
                                                                   std::string(msg::EnumName(sm_.state())) + ": " +
                                                                   sm_.reason());
  }
  out.setpoint = Setpoint(k);
  if (out.setpoint && out.setpoint->baselink_rpy_valid && !gm_.interval_problem().empty())
    k.Log(LogLine::Level::kWarn, gm_.interval_problem());
  out.mode = ModeState(k);
  out.magnet = magnet_.TakeCommand(frame.now.ns);
  out.status = std::string(msg::EnumName(sm_.state())) + " (" + std::string(msg::EnumName(k.in.board_arm)) +
               "): " + sm_.reason();
  return out;
}

SupervisorInputs Supervisor::ReadInputs(const SupervisorFrame& f) {
  const double t = f.now.seconds();
  SupervisorInputs in;
  if (f.state.fresh) {
    const auto& s = *f.state.value;
    in.estimator_healthy = s.valid && s.health == delta_msg_EST_OK;
    in.estimator_reason = s.health_reason;
    in.p_W = Eigen::Vector3d(s.p_WC_m[0], s.p_WC_m[1], s.p_WC_m[2]);
    in.v_W = Eigen::Vector3d(s.v_WC_mps[0], s.v_WC_mps[1], s.v_WC_mps[2]);
    in.yaw = YawOf(s.q_WC);
  } else {
    in.estimator_reason = f.state.value ? "robot state stale" : "no robot state";
  }
  // A safe value (stage NONE: the allocator's own inputs are stale or its step failed) means zero
  // thrust and is acted on at once; solver failures with a fallback stage only when repeated.
  if (f.flight.fresh && f.flight.updated) failed_allocations_ = f.flight.value->solver_ok ? 0 : failed_allocations_ + 1;
  if (!f.flight.fresh) {
    in.allocator_reason = "flight allocator command stale";
  } else if (f.flight.value->stage == delta_msg_STAGE_NONE) {
    in.allocator_reason = "flight allocator publishes its safe value (its inputs are stale or it failed)";
  } else if (failed_allocations_ >= kMaxFailedAllocations) {
    in.allocator_reason = "flight allocation failed " + std::to_string(failed_allocations_) + " times in a row";
  } else {
    in.allocator_alive = true;
  }
  in.board_arm = BoardArmFrom(f.board_status.fresh, f.board_status.value.value_or(msg::BoardStatus{}));
  in.imu_at_rest = f.imu.fresh && ImuAtRest(*f.imu.value);
  if (f.state.fresh && f.state.value->contact_valid) in.contact_z_m = f.state.value->p_WContact_m[2];
  if (f.flight.fresh) {
    const auto& c = *f.flight.value;
    in.thrust_N = 0.0;
    for (int i = 0; i < c.rotor_count; ++i) in.thrust_N += c.thrust_N[i];
  }
  const bool low =
      f.battery.fresh && f.battery.value->voltage_valid && f.battery.value->voltage_V < config_.low_voltage_V;
  if (!low)
    low_since_s_ = -1.0;
  else if (low_since_s_ < 0)
    low_since_s_ = t;
  in.battery_low = low && t - low_since_s_ >= config_.low_duration_s;
  return in;
}

PreArmInputs Supervisor::PreArm(const SupervisorFrame& f, const SupervisorInputs& in) const {
  PreArmInputs p;
  p.estimator_healthy = in.estimator_healthy;
  p.estimator_reason = in.estimator_reason;
  p.board_status_fresh = f.board_status.fresh;
  if (p.board_status_fresh) {
    const auto& b = *f.board_status.value;
    p.board_link_up = b.link_up;
    p.board_error = b.last_error;
    p.board_refused_topics = static_cast<int>(b.refused_topics);
  }
  p.board_arm = in.board_arm;
  p.battery_fresh = f.battery.fresh;
  if (p.battery_fresh) {
    p.battery_voltage_valid = f.battery.value->voltage_valid;
    p.battery_V = f.battery.value->voltage_V;
  }
  p.low_voltage_V = config_.low_voltage_V;
  p.joints_expected = desc_.joint_count();
  p.gimbals_expected = desc_.link_count();
  if (f.state.fresh) {
    const auto& s = *f.state.value;
    p.joints_rad.assign(s.joint_angle_rad, s.joint_angle_rad + s.joint_count);
    p.gimbal_count = s.gimbal_count;
  }
  p.joint_lower_rad = desc_.joint.lower_rad;
  p.joint_upper_rad = desc_.joint.upper_rad;
  // The servos hold a commanded limit to within their resolution (4096 counts per turn, 2:1).
  p.joint_tolerance_rad = 0.01;
  p.allocator_fresh = f.flight.fresh;
  if (p.allocator_fresh) {
    const auto& c = *f.flight.value;
    p.allocator_solving = c.solver_ok && c.stage != delta_msg_STAGE_NONE;
    p.allocator_reason =
        std::string("stage ") + std::string(msg::EnumName(c.stage)) + (c.solver_ok ? "" : ", solver failed");
  }
  return p;
}

bool Supervisor::BoardKnownAtStartUp(const Tick& k) {
  if (board_adopted_) return true;
  if (!ticked_) first_tick_ns_ = k.f.now.ns;
  ticked_ = true;
  // Commanding "disarmed" to a board a dead predecessor left flying would drop the robot: learn
  // the board's state first (the bridge's status comes at 10 Hz), for at most kStartUpWaitNs.
  if (k.f.board_status.fresh) {
    board_adopted_ = true;
    // Standing or rolling (the link plane within ~45 deg of vertical): no flight looks like that.
    const bool on_frames =
        k.in.estimator_healthy && k.f.state.value && control::PlaneTilt(MeasuredAttitude(k.f)) > kOnFramesTiltRad;
    if (sm_.AdoptArmedBoard(k.f.now, k.in.board_arm, on_frames)) k.Log(LogLine::Level::kWarn, sm_.reason());
  } else if (k.f.now.ns - first_tick_ns_ >= kStartUpWaitNs) {
    board_adopted_ = true;
    k.Log(LogLine::Level::kInfo, "no board status within " + std::to_string(kStartUpWaitNs / 1'000'000) +
                                     " ms of start-up: commanding disarmed");
  }
  return board_adopted_;
}

std::string Supervisor::GroundCommandProblem(const SupervisorFrame& f) {
  if (!f.ground.fresh) return "ground allocator command stale";
  if (f.ground.value->stage == delta_msg_STAGE_NONE) return "ground allocator publishes its safe value";
  return "";
}

void Supervisor::SuperviseGround(const Tick& k) {
  const SupervisorFrame& f = k.f;
  const core::Time t = f.now;
  // Resting at the end of DOWN the frames carry the robot and the allocator's thrust is not sent:
  // its failures there (a lying robot is not its problem) are no reason to stop.
  // Near the end of DOWN the robot may tip onto its frames faster than the profile: failures
  // there start the rest at once instead of stopping the motors.
  const bool nearly_down =
      gm_.mode() == delta_msg_GM_DOWN && f.state.value && control::PlaneTilt(MeasuredAttitude(f)) < kNearlyLyingRad;
  if (nearly_down && f.ground.fresh && !f.ground.value->solver_ok) gm_.Rest(t);
  const bool resting = gm_.mode() == delta_msg_GM_DOWN && (gm_.thrust_scale(t) < 1.0 || nearly_down);
  if (f.ground.fresh && f.ground.updated)
    failed_ground_allocations_ = f.ground.value->solver_ok || resting ? 0 : failed_ground_allocations_ + 1;
  if (gm_.mode() == delta_msg_GM_FLYING) return;
  // On the ground the safe action is to stop the motors: the frames carry the robot.
  std::string why;
  if (!k.in.estimator_healthy)
    why = "failsafe: estimator unhealthy (" + k.in.estimator_reason + "), motors stopped on the ground";
  else if (const std::string problem = GroundCommandProblem(f); !problem.empty())
    why = "failsafe: " + problem + ", motors stopped on the ground";
  else if (const double lean = f.state.value ? gm_.FallenLean(MeasuredAttitude(f)) : 0.0; lean > 0.0) {
    char b[120];
    std::snprintf(b, sizeof b, "failsafe: fell over (link plane %.2f rad from vertical, limit %.2f)", lean,
                  config_.ground.fallen_rad);
    why = std::string(b) + ", motors stopped on the ground";
  } else if (failed_ground_allocations_ >= kMaxFailedAllocations) {
    why = "failsafe: ground allocation failed " + std::to_string(failed_ground_allocations_) +
          " times in a row, motors stopped on the ground";
  }
  if (sm_.state() != delta_msg_FS_ARM_ON) why = "left ARM_ON (" + sm_.reason() + ")";
  if (!why.empty()) {
    if (sm_.state() == delta_msg_FS_ARM_ON) sm_.Update(t, k.in, Request::kHalt, nullptr);
    gm_.Abort(why);
    ground_failsafe_ = true;
    ground_failsafe_reason_ = why;
    k.Log(LogLine::Level::kWarn, why);
  }
}

}  // namespace delta::supervision
